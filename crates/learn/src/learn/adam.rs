//! Adam with its state in the open (dfdx 0.13's `Adam` keeps its moments private, and a
//! checkpoint must hold them). PyTorch's formula, without weight decay or AMSGrad:
//!
//! t ← t + 1; m ← β₁m + (1 − β₁)g; v ← β₂v + (1 − β₂)g²;
//! θ ← θ − (lr / (1 − β₁ᵗ)) · m / (√v / √(1 − β₂ᵗ) + ε)

use rayon::prelude::*;

use crate::learn::nn::{Mlp, CHUNK};

#[derive(Clone, Debug, PartialEq)]
pub struct Adam {
    pub lr: f32,
    pub beta1: f32,
    pub beta2: f32,
    pub eps: f32,
    /// Steps taken.
    pub t: u64,
    /// First and second moments, one flat vector per parameter of the network (`Mlp::params`
    /// order).
    pub m: Vec<Vec<f32>>,
    pub v: Vec<Vec<f32>>,
}

impl Adam {
    /// Adam for `net` with PyTorch's defaults β = (0.9, 0.999), ε = 1e−8.
    pub fn new(net: &Mlp, lr: f32) -> Self {
        let zeros: Vec<Vec<f32>> = net
            .params()
            .iter()
            .map(|(_, p)| vec![0.0; p.len()])
            .collect();
        Self {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            t: 0,
            m: zeros.clone(),
            v: zeros,
        }
    }

    /// One step on `net` with the gradients of its parameters, `grads[i]` for `net.params()[i]`.
    pub fn step(&mut self, net: &mut Mlp, grads: &[Vec<f32>]) {
        self.t += 1;
        let t = self.t as i32;
        let c1 = 1.0 - f64::from(self.beta1).powi(t);
        let c2 = 1.0 - f64::from(self.beta2).powi(t);
        let step_size = (f64::from(self.lr) / c1) as f32;
        let c2_sqrt = c2.sqrt() as f32;
        let (b1, b2, eps) = (self.beta1, self.beta2, self.eps);
        let params = net.params_mut().into_iter().zip(grads);
        for ((p, g), (m, v)) in params.zip(self.m.iter_mut().zip(&mut self.v)) {
            assert_eq!(p.len(), g.len(), "a gradient per parameter value");
            // Element by element, so chunks on several threads give the same bits.
            let chunks = p.values.par_chunks_mut(CHUNK).zip(g.par_chunks(CHUNK));
            let moments = m.par_chunks_mut(CHUNK).zip(v.par_chunks_mut(CHUNK));
            chunks.zip(moments).for_each(|((theta, g), (m, v))| {
                for (((theta, g), m), v) in theta.iter_mut().zip(g).zip(m).zip(v) {
                    *m = b1 * *m + (1.0 - b1) * g;
                    *v = b2 * *v + (1.0 - b2) * g * g;
                    *theta -= step_size * *m / (v.sqrt() / c2_sqrt + eps);
                }
            });
        }
    }
}
