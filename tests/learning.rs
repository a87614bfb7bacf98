//! Learning is not broken: on the search task (the one whose reward shows progress soonest,
//! docs/LEARNING.md), each algorithm's trained deterministic policy beats the zero and the random
//! policies on mean return, on the same evaluation episodes, by a clear margin.

use repro_learn::eval::{evaluate, EvalSpec, Metrics};
use repro_learn::learn::agent::Algorithm;
use repro_learn::learn::train::{TrainSpec, Trainer};
use repro_learn::learn::weights::ActorInfo;
use repro_learn::policy::{ActorPolicy, Policy, PolicySpec};
use repro_sim::env::{EnvConfig, Task};

/// Env steps of training: enough for all three at this size (docs/LEARNING.md).
const STEPS: u64 = 40_000;
/// Mean return the trained policy must exceed the better baseline by.
const MARGIN: f64 = 40.0;

fn mean_return(spec: &EvalSpec, policy: &PolicySpec) -> f64 {
    let cfg = spec.cfg;
    Metrics::of(
        &evaluate(spec, &|| policy.build(&cfg, 0)).unwrap(),
        spec.seed,
    )
    .mean_return
}

#[test]
fn each_algorithm_beats_zero_and_random() {
    let cfg = EnvConfig::default();
    let eval = EvalSpec {
        task: Task::Search,
        cfg,
        max_steps: Task::Search.default_max_steps(),
        seed: 0,
        episodes: 300,
        threads: 2,
        batch: 100,
    };
    let zero = mean_return(&eval, &PolicySpec::Zero);
    let random = mean_return(&eval, &PolicySpec::Random);
    let bar = zero.max(random) + MARGIN;
    let mut report = Vec::new();
    for algorithm in Algorithm::ALL {
        let mut spec = TrainSpec::new(Task::Search, algorithm, STEPS, 32, 0);
        spec.agent.hidden = vec![32, 32];
        spec.warmup = 5_000;
        spec.replay_capacity = STEPS as usize;
        let mut trainer = Trainer::new(spec.clone());
        trainer.run(|_| {});
        let info = ActorInfo::new(Task::Search, spec.agent.hidden.clone(), &cfg);
        let actor = ActorPolicy::new(trainer.agent.actor.clone(), info, cfg.thrust_max);
        let learned = Metrics::of(
            &evaluate(&eval, &|| Box::new(actor.clone()) as Box<dyn Policy>).unwrap(),
            eval.seed,
        )
        .mean_return;
        report.push(format!("{}: {learned:.1}", algorithm.name()));
        assert!(
            learned > bar,
            "{} reached mean return {learned:.1}; zero {zero:.1}, random {random:.1}, bar {bar:.1}",
            algorithm.name()
        );
    }
    eprintln!("zero {zero:.1}, random {random:.1}; {}", report.join(", "));
}
