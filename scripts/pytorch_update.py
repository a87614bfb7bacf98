#!/usr/bin/env python3
"""The PyTorch reference of `cargo bench --bench update`: the same update on the same shapes.

One update of DDPG, TD3 or DDPG-3C in the style of CleanRL's `ddpg_continuous_action.py` and
`td3_continuous_action.py` (DDPG-3C is the three-critic variant whose target is the mean of the
two lowest target critics), with SPEC §4's settings and the project's shapes: 10-value states,
2-value actions, 400-300 networks, Adam at 1e-3, gamma 0.99, tau 0.005; TD3 with policy delay 2
and target noise clip(N(0, 0.2), -0.5, 0.5). Each critic has its own Adam, as in the Rust agent.

Prints `update.pytorch.<algo>.b<batch>.t<threads>: <ms> ms`, the mean over the same repetitions
as the Rust bench (3 warm-up updates, then 30 at batch 256 and 10 at batch 1024). Not part of CI;
`scripts/bench.sh` runs it when `$PYTHON` (default python3) can import torch.
"""
import sys
import time

import torch
from torch import nn

OBS, ACT, HIDDEN = 10, 2, (400, 300)
GAMMA, TAU, LR = 0.99, 0.005, 1e-3
ALGOS = {
    # name: (critics, reduce, policy delay, target noise (sigma, clip) or None)
    "ddpg": (1, "single", 1, None),
    "td3": (2, "min", 2, (0.2, 0.5)),
    "ddpg3c": (3, "mean_lowest_2", 1, None),
}


def mlp(inputs, outputs, tanh):
    layers = [nn.Linear(inputs, HIDDEN[0]), nn.ReLU(), nn.Linear(HIDDEN[0], HIDDEN[1]), nn.ReLU(),
              nn.Linear(HIDDEN[1], outputs)]
    if tanh:
        layers.append(nn.Tanh())
    return nn.Sequential(*layers)


class Agent:
    def __init__(self, algo):
        self.critics_n, self.reduce, self.delay, self.noise = ALGOS[algo]
        self.actor = mlp(OBS, ACT, True)
        self.actor_target = mlp(OBS, ACT, True)
        self.actor_target.load_state_dict(self.actor.state_dict())
        self.critics = [mlp(OBS + ACT, 1, False) for _ in range(self.critics_n)]
        self.critic_targets = [mlp(OBS + ACT, 1, False) for _ in range(self.critics_n)]
        for q, t in zip(self.critics, self.critic_targets):
            t.load_state_dict(q.state_dict())
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=LR)
        self.critic_opts = [torch.optim.Adam(q.parameters(), lr=LR) for q in self.critics]
        self.updates = 0

    def update(self, obs, act, rew, next_obs, done):
        # ALGO LOGIC: the target value y = r + gamma (1 - d) reduce(Q'_i(s', a'))
        with torch.no_grad():
            next_act = self.actor_target(next_obs)
            if self.noise is not None:
                sigma, clip = self.noise
                next_act = (next_act + (torch.randn_like(next_act) * sigma).clamp(-clip, clip)).clamp(-1, 1)
            sa = torch.cat([next_obs, next_act], 1)
            q_next = torch.cat([t(sa) for t in self.critic_targets], 1)  # [n, critics]
            if self.reduce == "single":
                q_next = q_next[:, :1]
            elif self.reduce == "min":
                q_next = q_next.min(1, keepdim=True).values
            else:
                q_next = q_next.sort(1).values[:, :2].mean(1, keepdim=True)
            y = rew + GAMMA * (1 - done) * q_next
        sa = torch.cat([obs, act], 1)
        for q, opt in zip(self.critics, self.critic_opts):
            loss = nn.functional.mse_loss(q(sa), y)
            opt.zero_grad()
            loss.backward()
            opt.step()
        self.updates += 1
        if self.updates % self.delay == 0:
            actor_loss = -self.critics[0](torch.cat([obs, self.actor(obs)], 1)).mean()
            self.actor_opt.zero_grad()
            actor_loss.backward()
            self.actor_opt.step()
            with torch.no_grad():
                for net, target in [(self.actor, self.actor_target)] + list(zip(self.critics, self.critic_targets)):
                    for p, tp in zip(net.parameters(), target.parameters()):
                        tp.data.copy_(TAU * p.data + (1 - TAU) * tp.data)


def time_updates(algo, n, threads):
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    agent = Agent(algo)
    obs, act, rew = torch.rand(n, OBS), torch.rand(n, ACT), torch.rand(n, 1)
    next_obs, done = torch.rand(n, OBS), torch.zeros(n, 1)
    for _ in range(3):
        agent.update(obs, act, rew, next_obs, done)
    reps = 10 if n >= 1024 else 30
    started = time.perf_counter()
    for _ in range(reps):
        agent.update(obs, act, rew, next_obs, done)
    return (time.perf_counter() - started) / reps


def main(filters):
    for algo in ALGOS:
        for n in (256, 1024):
            for threads in (1, 2):
                name = f"update.pytorch.{algo}.b{n}.t{threads}"
                if filters and not any(f in name for f in filters):
                    continue
                print(f"{name}: {time_updates(algo, n, threads) * 1e3:.2f} ms", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
