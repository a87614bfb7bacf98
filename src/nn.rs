//! Multilayer perceptrons on dfdx 0.13 (CPU) with sizes fixed at run time, so that one type
//! serves the 6- and 10-value states, the 400-300 networks of Table 2 and smaller ones.
//!
//! A network is a list of dense layers y = x·Wᵀ + b with ReLU between them. The first layer may
//! take its input in several parts, one weight matrix each, summed: a critic's
//! Q(s, a) = ReLU(s·W_sᵀ + a·W_aᵀ + b)… is exactly a layer on the concatenation [s, a], without
//! building it.
//!
//! Shapes: a batch of inputs is `[batch, features]`; W is `[out, in]`, b is `[out]`.

use dfdx::prelude::*;
use rand::Rng as _;

use crate::rng::Rng;

/// The device: dfdx's CPU backend. Its matmul is the `gemm` crate, run on the current rayon
/// pool; it splits only output tiles across threads, so results do not depend on the thread
/// count.
pub type Dev = Cpu;
/// `[rows, cols]` f32 tensor.
pub type Matrix<T = NoneTape> = Tensor<(usize, usize), f32, Dev, T>;
/// `[len]` f32 tensor.
pub type Vector = Tensor<(usize,), f32, Dev>;

/// What follows the last layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// tanh, for an actor's action in [−1, 1].
    Tanh,
    /// Nothing, for a critic's value.
    Linear,
}

/// Layer sizes: the input parts, the hidden widths and the output width.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Arch {
    pub inputs: Vec<usize>,
    pub hidden: Vec<usize>,
    pub output: usize,
}

impl Arch {
    /// Input width of each layer after the first.
    fn widths(&self) -> Vec<(usize, usize)> {
        let mut dims = vec![self.inputs.iter().sum::<usize>()];
        dims.extend(&self.hidden);
        dims.push(self.output);
        dims.windows(2).map(|w| (w[0], w[1])).collect()
    }
}

/// A multilayer perceptron. `first` holds one weight matrix per input part; `weights[i]` and
/// `biases[i]` are layer i (layer 0's weights are `first`).
#[derive(Clone, Debug)]
pub struct Mlp {
    pub arch: Arch,
    pub output: Output,
    pub first: Vec<Matrix>,
    pub weights: Vec<Matrix>,
    pub biases: Vec<Vector>,
}

impl Mlp {
    /// PyTorch's default initialization of `nn.Linear`: weights and biases uniform in
    /// ±1/√fan_in, drawn from `rng` layer by layer, weights row-major then bias.
    pub fn new(dev: &Dev, arch: Arch, output: Output, rng: &mut Rng) -> Self {
        let widths = arch.widths();
        let mut uniform = |n: usize, fan_in: usize| -> Vec<f32> {
            let bound = 1.0 / (fan_in as f32).sqrt();
            (0..n).map(|_| rng.gen_range(-bound..bound)).collect()
        };
        let fan0 = widths[0].0;
        let out0 = widths[0].1;
        let mut first = Vec::new();
        for &part in &arch.inputs {
            first.push(dev.tensor_from_vec(uniform(out0 * part, fan0), (out0, part)));
        }
        let mut biases = vec![dev.tensor_from_vec(uniform(out0, fan0), (out0,))];
        let mut weights = Vec::new();
        for &(fan_in, out) in &widths[1..] {
            weights.push(dev.tensor_from_vec(uniform(out * fan_in, fan_in), (out, fan_in)));
            biases.push(dev.tensor_from_vec(uniform(out, fan_in), (out,)));
        }
        Self {
            arch,
            output,
            first,
            weights,
            biases,
        }
    }

    /// A network of the given shape with every parameter 0 (to be loaded into).
    pub fn zeros(dev: &Dev, arch: Arch, output: Output) -> Self {
        let widths = arch.widths();
        let (_, out0) = widths[0];
        Self {
            first: arch
                .inputs
                .iter()
                .map(|&p| dev.zeros_like(&(out0, p)))
                .collect(),
            weights: widths[1..]
                .iter()
                .map(|&(i, o)| dev.zeros_like(&(o, i)))
                .collect(),
            biases: widths.iter().map(|&(_, o)| dev.zeros_like(&(o,))).collect(),
            arch,
            output,
        }
    }

    /// Every parameter with its name, in a fixed order: layer by layer, weights then bias.
    /// Names: `l0.weight` (or `l0.weight.0`, `l0.weight.1`, … for a first layer in parts),
    /// `l0.bias`, `l1.weight`, ….
    pub fn params(&self) -> Vec<(String, &dyn Param)> {
        let mut out: Vec<(String, &dyn Param)> = Vec::new();
        let parts = self.first.len();
        for (i, w) in self.first.iter().enumerate() {
            let name = if parts == 1 {
                "l0.weight".to_string()
            } else {
                format!("l0.weight.{i}")
            };
            out.push((name, w));
        }
        out.push(("l0.bias".to_string(), &self.biases[0]));
        for (k, (w, b)) in self.weights.iter().zip(&self.biases[1..]).enumerate() {
            out.push((format!("l{}.weight", k + 1), w));
            out.push((format!("l{}.bias", k + 1), b));
        }
        out
    }

    /// The same parameters as `params`, mutable, in the same order.
    pub fn params_mut(&mut self) -> Vec<&mut dyn Param> {
        let mut out: Vec<&mut dyn Param> = Vec::new();
        let (first_b, rest_b) = self.biases.split_at_mut(1);
        for w in &mut self.first {
            out.push(w);
        }
        out.push(&mut first_b[0]);
        for (w, b) in self.weights.iter_mut().zip(rest_b) {
            out.push(w);
            out.push(b);
        }
        out
    }

    /// Number of scalar parameters.
    pub fn len(&self) -> usize {
        self.params().iter().map(|(_, p)| p.len()).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Forward through the network with the parameters on the tape of the input (for their
    /// gradients) or not (`params_taped = false`: the gradient that matters flows to the
    /// input; dfdx 0.13's backward still computes the weights' gradients, which nobody reads).
    /// `parts[i]`: `[batch, arch.inputs[i]]`; result `[batch, arch.output]`.
    pub fn forward<T>(&self, parts: Vec<Matrix<T>>, params_taped: bool) -> Matrix<T>
    where
        T: Tape<f32, Dev> + Merge<T> + Merge<NoneTape>,
    {
        assert_eq!(
            parts.len(),
            self.first.len(),
            "one input part per first-layer matrix"
        );
        let tape = |w: &Matrix| -> Matrix<T> {
            if params_taped {
                w.retaped::<T>()
            } else {
                w.clone().put_tape(T::default())
            }
        };
        let bias = |b: &Vector, shape: (usize, usize)| -> Matrix<T> {
            let b = if params_taped {
                b.retaped::<T>()
            } else {
                b.clone().put_tape(T::default())
            };
            b.broadcast_like::<_, Axis<0>>(&shape)
        };
        let mut x: Option<Matrix<T>> = None;
        for (part, w) in parts.into_iter().zip(&self.first) {
            // [batch, part] · [part, out0] → [batch, out0]
            let y = part.matmul(tape(w).permute::<_, Axes2<1, 0>>());
            x = Some(match x {
                None => y,
                Some(acc) => acc + y,
            });
        }
        let mut x = x.expect("at least one input part");
        let shape = *x.shape();
        x = x + bias(&self.biases[0], shape);
        for (w, b) in self.weights.iter().zip(&self.biases[1..]) {
            x = x.relu();
            // [batch, in] · [in, out] → [batch, out]
            x = x.matmul(tape(w).permute::<_, Axes2<1, 0>>());
            let shape = *x.shape();
            x = x + bias(b, shape);
        }
        match self.output {
            Output::Tanh => x.tanh(),
            Output::Linear => x,
        }
    }
}

/// A parameter tensor seen as a flat f32 slice, whatever its shape.
pub trait Param {
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn dims(&self) -> Vec<usize>;
    fn values(&self) -> Vec<f32>;
    fn set_values(&mut self, values: &[f32]);
    /// This parameter's gradient in `grads`, read in place (zeros when it took no part).
    fn grad<'g>(&self, grads: &'g mut Gradients<f32, Dev>) -> &'g [f32];
}

macro_rules! impl_param {
    ($t:ty) => {
        impl Param for $t {
            fn len(&self) -> usize {
                HasShape::shape(self).num_elements()
            }
            fn dims(&self) -> Vec<usize> {
                HasShape::shape(self).concrete().into_iter().collect()
            }
            fn values(&self) -> Vec<f32> {
                self.as_vec()
            }
            fn set_values(&mut self, values: &[f32]) {
                self.copy_from(values);
            }
            fn grad<'g>(&self, grads: &'g mut Gradients<f32, Dev>) -> &'g [f32] {
                grads.get_or_alloc_mut(self).expect("CPU allocation")
            }
        }
    };
}

impl_param!(Matrix);
impl_param!(Vector);
