//! Multilayer perceptrons with sizes fixed at run time (the 6- and 10-value states, the 400-300
//! networks of Table 2 and smaller ones), their forward pass and their backward pass written out.
//!
//! A network is a list of dense layers y = x·Wᵀ + b with ReLU between them. The first layer may
//! take its input in several parts, one weight matrix each, summed: a critic's
//! Q(s, a) = ReLU(s·W_sᵀ + a·W_aᵀ + b)… is exactly a layer on the concatenation [s, a], without
//! building it.
//!
//! Shapes: a batch of inputs is `[rows, features]` row-major; W is `[out, in]`, b is `[out]`.
//!
//! # The numbers are dfdx 0.13's
//! Every operation is the one dfdx 0.13 (CPU) performs for the same network written with its
//! tensor ops (`x.matmul(W.permute())`, a broadcast bias add, `relu`, `tanh`) and differentiated
//! by its tape: the same `gemm` calls with the same strides, gradients accumulated into zeroed
//! buffers, each element-wise step with the same roundings in the same order (`0.0 + f′·g` is
//! dfdx's `grad += f′·g` on a fresh buffer). The test module `dfdx_oracle` runs the updates both
//! ways and requires equal bits, so runs made before this module existed still reproduce.
//! What it does not do is what dfdx computes and throws away: gradients of inputs nobody asks
//! for, and of the critic's weights while the actor steps through it.
//!
//! # Kernels
//! That holds for the `portable` kernel, every network's default. A network `on` the `native`
//! kernel runs the same calls through `gemm` 0.19 with its AVX-512 kernels (faster where the CPU
//! has AVX-512F, other roundings): its numbers are its own, deterministic per kernel and CPU
//! path like the portable ones, and a run made on it is named apart (`TrainSpec::kernel`).

use rand::Rng as _;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::rng::Rng;

/// Element-wise passes over parameters run on the rayon pool in chunks of this many values;
/// each element's arithmetic is the same on any number of threads.
pub const CHUNK: usize = 16 * 1024;
/// Bias gradients: columns per task.
const COLUMNS: usize = 64;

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
    /// (input width, output width) of every layer.
    fn widths(&self) -> Vec<(usize, usize)> {
        let mut dims = vec![self.inputs.iter().sum::<usize>()];
        dims.extend(&self.hidden);
        dims.push(self.output);
        dims.windows(2).map(|w| (w[0], w[1])).collect()
    }
}

/// One parameter tensor: its shape and its values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub dims: Vec<usize>,
    pub values: Vec<f32>,
}

impl Param {
    fn zeros(dims: Vec<usize>) -> Self {
        let len = dims.iter().product();
        Self {
            dims,
            values: vec![0.0; len],
        }
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// A dense layer: one weight matrix `[out, part]` per input part (one part after the first
/// layer) and the bias `[out]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub weights: Vec<Param>,
    pub bias: Param,
}

/// The matmul a network runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kernel {
    /// `gemm` 0.15, as dfdx 0.13 calls it: dfdx's bytes (its FMA kernel on an x86-64 CPU with
    /// FMA, AVX-512 or not).
    #[default]
    Portable,
    /// `gemm` 0.19 with its AVX-512 kernels: only on a CPU with AVX-512F; other bytes.
    Native,
}

impl Kernel {
    /// Every kernel, in the order a flag's help lists them.
    pub const ALL: [Kernel; 2] = [Kernel::Portable, Kernel::Native];

    pub fn is_portable(&self) -> bool {
        *self == Kernel::Portable
    }

    /// Its name in flags, manifests and specs.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Portable => "portable",
            Kernel::Native => "native",
        }
    }

    /// Why this CPU cannot run the kernel, if it cannot: the native kernel needs AVX-512F
    /// (elsewhere gemm 0.19 would fall back to its FMA kernel, a third set of bytes under the
    /// native kernel's name).
    pub fn unavailable(self) -> Option<String> {
        match self {
            Kernel::Portable => None,
            Kernel::Native if has_avx512f() => None,
            Kernel::Native => Some(
                "the native kernel needs a CPU with AVX-512F, which this one lacks: use the \
                 portable kernel"
                    .into(),
            ),
        }
    }
}

fn has_avx512f() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx512f");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// A multilayer perceptron.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    pub arch: Arch,
    pub output: Output,
    pub layers: Vec<Layer>,
    /// The matmul its passes run on (`portable` unless set with `on`).
    pub kernel: Kernel,
}

/// Every layer's output (after its activation) of one forward pass, kept for the backward pass;
/// the last is the network's output.
#[derive(Clone, Debug)]
pub struct Activations {
    pub rows: usize,
    pub outputs: Vec<Vec<f32>>,
}

impl Activations {
    /// The network's output `[rows, arch.output]`.
    pub fn output(&self) -> &[f32] {
        self.outputs.last().expect("at least one layer")
    }
}

/// Which gradients a backward pass computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Wants {
    /// The gradients of every parameter (`Mlp::params` order).
    pub params: bool,
    /// The gradient of this input part.
    pub input: Option<usize>,
}

/// What a backward pass computed.
#[derive(Clone, Debug, Default)]
pub struct Grads {
    /// One buffer per parameter in `Mlp::params` order; empty unless `Wants::params`.
    pub params: Vec<Vec<f32>>,
    /// `[rows, arch.inputs[part]]` for `Wants::input = Some(part)`.
    pub input: Option<Vec<f32>>,
}

impl Mlp {
    /// PyTorch's default initialization of `nn.Linear`: weights and biases uniform in
    /// ±1/√fan_in, drawn from `rng` layer by layer, weights row-major then bias.
    pub fn new(arch: Arch, output: Output, rng: &mut Rng) -> Self {
        let mut net = Self::zeros(arch, output);
        let widths = net.arch.widths();
        for (layer, &(fan_in, _)) in net.layers.iter_mut().zip(&widths) {
            let bound = 1.0 / (fan_in as f32).sqrt();
            for p in layer.weights.iter_mut().chain([&mut layer.bias]) {
                p.values
                    .iter_mut()
                    .for_each(|x| *x = rng.gen_range(-bound..bound));
            }
        }
        net
    }

    /// A network of the given shape with every parameter 0 (to be loaded into).
    pub fn zeros(arch: Arch, output: Output) -> Self {
        let widths = arch.widths();
        let layers = widths
            .iter()
            .enumerate()
            .map(|(l, &(fan_in, out))| {
                let parts = if l == 0 {
                    arch.inputs.clone()
                } else {
                    vec![fan_in]
                };
                Layer {
                    weights: parts.iter().map(|&p| Param::zeros(vec![out, p])).collect(),
                    bias: Param::zeros(vec![out]),
                }
            })
            .collect();
        Self {
            arch,
            output,
            layers,
            kernel: Kernel::Portable,
        }
    }

    /// The network on `kernel`. Refusing a kernel the CPU lacks is the caller's
    /// (`Kernel::unavailable`); a network on it would run gemm 0.19's fallback.
    pub fn on(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// Every parameter with its name, in a fixed order: layer by layer, weights then bias.
    /// Names: `l0.weight` (or `l0.weight.0`, `l0.weight.1`, … for a first layer in parts),
    /// `l0.bias`, `l1.weight`, ….
    pub fn params(&self) -> Vec<(String, &Param)> {
        let mut out = Vec::new();
        for (l, layer) in self.layers.iter().enumerate() {
            let parts = layer.weights.len();
            for (i, w) in layer.weights.iter().enumerate() {
                let name = if parts == 1 {
                    format!("l{l}.weight")
                } else {
                    format!("l{l}.weight.{i}")
                };
                out.push((name, w));
            }
            out.push((format!("l{l}.bias"), &layer.bias));
        }
        out
    }

    /// The same parameters as `params`, mutable, in the same order.
    pub fn params_mut(&mut self) -> Vec<&mut Param> {
        self.layers
            .iter_mut()
            .flat_map(|l| l.weights.iter_mut().chain([&mut l.bias]))
            .collect()
    }

    /// Number of scalar parameters.
    pub fn len(&self) -> usize {
        self.params().iter().map(|(_, p)| p.len()).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The output `[rows, arch.output]` for the input parts `parts[i]`: `[rows, arch.inputs[i]]`.
    pub fn forward(&self, parts: &[&[f32]], rows: usize) -> Vec<f32> {
        let mut x = self.layer_forward(0, parts, rows);
        for l in 1..self.layers.len() {
            x = self.layer_forward(l, &[&x], rows);
        }
        x
    }

    /// `forward`, keeping every layer's output for `backward`.
    pub fn forward_traced(&self, parts: &[&[f32]], rows: usize) -> Activations {
        let mut outputs = vec![self.layer_forward(0, parts, rows)];
        for l in 1..self.layers.len() {
            let x = self.layer_forward(l, &[outputs.last().expect("layer 0")], rows);
            outputs.push(x);
        }
        Activations { rows, outputs }
    }

    /// Layer `l`: act(Σᵢ xᵢ·Wᵢᵀ + b), act = ReLU inside, `self.output` last.
    fn layer_forward(&self, l: usize, parts: &[&[f32]], rows: usize) -> Vec<f32> {
        let layer = &self.layers[l];
        assert_eq!(
            parts.len(),
            layer.weights.len(),
            "one input part per weight"
        );
        let mut z: Vec<f32> = Vec::new(); // [rows, out]
        for (i, (x, w)) in parts.iter().zip(&layer.weights).enumerate() {
            assert_eq!(
                x.len(),
                rows * w.dims[1],
                "input part {i}: [rows, width] values"
            );
            if i == 0 {
                z = matmul_by_transpose(self.kernel, x, w);
            } else {
                let y = matmul_by_transpose(self.kernel, x, w);
                z.iter_mut().zip(&y).for_each(|(z, y)| *z += y);
            }
        }
        let b = &layer.bias.values;
        // One loop per activation, so that ReLU's vectorizes.
        match (l + 1 == self.layers.len()).then_some(self.output) {
            None => add_bias_then(&mut z, b, |x| x.max(0.0)),
            Some(Output::Tanh) => add_bias_then(&mut z, b, f32::tanh),
            Some(Output::Linear) => add_bias_then(&mut z, b, |x| x),
        }
        z
    }

    /// Back-propagates `grad_out` (∂L/∂output, `[rows, arch.output]`) through the forward pass
    /// `trace` of the inputs `parts`, computing only what `wants` asks for.
    pub fn backward(
        &self,
        parts: &[&[f32]],
        trace: &Activations,
        grad_out: &[f32],
        wants: Wants,
    ) -> Grads {
        let rows = trace.rows;
        let mut grads = Grads::default();
        // One buffer per parameter, filled from the last layer down.
        let mut params_rev: Vec<Vec<f32>> = Vec::new();
        // ∂L/∂(this layer's output), after its activation.
        let mut g = grad_out.to_vec();
        for l in (0..self.layers.len()).rev() {
            let layer = &self.layers[l];
            let out = layer.bias.len();
            let y = &trace.outputs[l];
            // ∂L/∂z of z = Σᵢ xᵢ·Wᵢᵀ + b: the activation's derivative (from its output y),
            // then the sum's (1). One loop per activation, as in the forward pass.
            match (l + 1 == self.layers.len()).then_some(self.output) {
                None => times_derivative(&mut g, y, |y| f32::from(u8::from(y > 0.0))), // [x > 0]
                Some(Output::Tanh) => times_derivative(&mut g, y, |y| 1.0 - y.powi(2)),
                Some(Output::Linear) => times_derivative(&mut g, y, |_| 1.0),
            }
            let inputs: Vec<&[f32]> = if l == 0 {
                parts.to_vec()
            } else {
                vec![&trace.outputs[l - 1]]
            };
            if wants.params {
                // ∂L/∂b: Σ over rows, row by row; columns apart on the pool.
                let mut db = vec![0.0f32; out];
                db.par_chunks_mut(COLUMNS).enumerate().for_each(|(c, db)| {
                    for row in g.chunks_exact(out) {
                        let row = &row[c * COLUMNS..];
                        db.iter_mut().zip(row).for_each(|(d, g)| *d += g);
                    }
                });
                params_rev.push(db);
            }
            // ∂L/∂Wᵢ and ∂L/∂(the input below) are independent: side by side.
            let below = match (l, wants.input) {
                (0, None) => None,
                (0, Some(part)) => Some(&layer.weights[part]),
                _ => Some(&layer.weights[0]),
            };
            let (dws, dx) = rayon::join(
                || {
                    let pairs = inputs.iter().zip(&layer.weights);
                    let grad = |(x, w): (&&[f32], &Param)| {
                        let mut dw = vec![0.0f32; w.len()];
                        grad_of_weight(self.kernel, x, &g, rows, &mut dw);
                        dw
                    };
                    if wants.params {
                        pairs.map(grad).collect()
                    } else {
                        Vec::new()
                    }
                },
                || {
                    below.map(|w| {
                        let mut dx = vec![0.0f32; rows * w.dims[1]];
                        grad_of_input(self.kernel, &g, w, &mut dx);
                        dx
                    })
                },
            );
            params_rev.extend(dws.into_iter().rev());
            if l == 0 {
                grads.input = dx;
            } else {
                g = dx.expect("the gradient below");
            }
        }
        params_rev.reverse();
        grads.params = params_rev;
        grads
    }
}

/// z ← f(z + b) row by row for z `[rows, out]`, b `[out]`, chunks of rows on the pool.
fn add_bias_then(z: &mut [f32], b: &[f32], f: impl Fn(f32) -> f32 + Sync) {
    let out = b.len();
    z.par_chunks_mut(CHUNK.div_ceil(out) * out).for_each(|z| {
        for row in z.chunks_exact_mut(out) {
            row.iter_mut().zip(b).for_each(|(x, b)| *x = f(*x + b));
        }
    });
}

/// g ← 0 + (0 + f′(y)·g) element by element, chunks on the pool: dfdx's backward of the
/// activation (`grad += f′·g` on a zeroed buffer), then of the bias add (`grad += 1·g`).
fn times_derivative(g: &mut [f32], y: &[f32], df: impl Fn(f32) -> f32 + Sync) {
    g.par_chunks_mut(CHUNK)
        .zip(y.par_chunks(CHUNK))
        .for_each(|(g, y)| {
            for (g, &y) in g.iter_mut().zip(y) {
                *g = 0.0 + (0.0 + df(y) * *g);
            }
        });
}

/// `x·Wᵀ` for x `[rows, in]`, W `[out, in]`, in a new buffer `[rows, out]`: dfdx's forward
/// matmul of `x` by `W.permute()`, whose strides are `[1, in]`. The buffer starts
/// uninitialized: without `accum`, gemm writes every element and reads none.
fn matmul_by_transpose(kernel: Kernel, x: &[f32], w: &Param) -> Vec<f32> {
    let (out, inp) = (w.dims[0], w.dims[1]);
    let rows = x.len() / inp;
    let mut y = Vec::with_capacity(rows * out);
    let dst = Dst {
        ptr: y.as_mut_ptr(),
        len: rows * out,
        strides: [out, 1],
    };
    // SAFETY: `dst` is the vector's own allocation of rows·out values, which gemm writes in
    // full (contiguous strides, no accumulation) before `set_len` exposes them.
    unsafe {
        matmul_into(
            kernel,
            (rows, inp, out),
            false,
            x,
            [inp, 1],
            &w.values,
            [1, inp],
            dst,
        );
        y.set_len(rows * out);
    }
    y
}

/// `dx += g·W` for g `[rows, out]`, W `[out, in]`, dx `[rows, in]`: dfdx's gradient of a
/// matmul's left operand.
fn grad_of_input(kernel: Kernel, g: &[f32], w: &Param, dx: &mut [f32]) {
    let (out, inp) = (w.dims[0], w.dims[1]);
    let rows = g.len() / out;
    matmul(
        kernel,
        (rows, out, inp),
        true,
        g,
        [out, 1],
        &w.values,
        [inp, 1],
        dx,
        [inp, 1],
    );
}

/// `dW += (xᵀ·g)ᵀ` for x `[rows, in]`, g `[rows, out]`, dW `[out, in]`: dfdx's gradient of the
/// permuted weight, written through the permutation's strides.
fn grad_of_weight(kernel: Kernel, x: &[f32], g: &[f32], rows: usize, dw: &mut [f32]) {
    let inp = x.len() / rows;
    let out = g.len() / rows;
    matmul(
        kernel,
        (inp, rows, out),
        true,
        x,
        [1, inp],
        g,
        [out, 1],
        dw,
        [1, inp],
    );
}

/// `c (+)= a·b` for a `[m, k]`, b `[k, n]`, c `[m, n]` (read only with `accum`), each given
/// by `[row, column]` strides.
#[allow(clippy::too_many_arguments)]
fn matmul(
    kernel: Kernel,
    dims: (usize, usize, usize),
    accum: bool,
    a: &[f32],
    astr: [usize; 2],
    b: &[f32],
    bstr: [usize; 2],
    c: &mut [f32],
    cstr: [usize; 2],
) {
    let dst = Dst {
        ptr: c.as_mut_ptr(),
        len: c.len(),
        strides: cstr,
    };
    // SAFETY: `c` is initialized and borrowed mutably, so it overlaps neither operand.
    unsafe { matmul_into(kernel, dims, accum, a, astr, b, bstr, dst) }
}

/// A matmul's destination: `len` values at `ptr`, reached through `[row, column]` strides.
struct Dst {
    ptr: *mut f32,
    len: usize,
    strides: [usize; 2],
}

/// `matmul` into a raw destination, with the arguments dfdx 0.13's `MatMulImpl<f32> for Cpu`
/// passes to `gemm`, on the current rayon pool, through `kernel`'s `gemm`. Either splits only
/// output tiles across threads, so the result does not depend on the thread count.
///
/// # Safety
/// `c.ptr` is valid for writes of `c.len` values that overlap neither operand, and initialized
/// when `accum`.
#[allow(clippy::too_many_arguments)]
unsafe fn matmul_into(
    kernel: Kernel,
    (m, k, n): (usize, usize, usize),
    accum: bool,
    a: &[f32],
    astr: [usize; 2],
    b: &[f32],
    bstr: [usize; 2],
    c: Dst,
) {
    let last = |s: [usize; 2], r: usize, c: usize| (r - 1) * s[0] + (c - 1) * s[1];
    assert!(m > 0 && k > 0 && n > 0);
    assert!(last(astr, m, k) < a.len() && last(bstr, k, n) < b.len());
    assert!(last(c.strides, m, n) < c.len);
    let cstr = c.strides;
    let threads = rayon::current_num_threads();
    // The same arguments to either crate's `gemm` (one signature).
    macro_rules! call {
        ($gemm:path, $parallelism:expr) => {
            $gemm(
                m,
                n,
                k,
                c.ptr,
                cstr[1] as isize,
                cstr[0] as isize,
                accum,
                a.as_ptr(),
                astr[1] as isize,
                astr[0] as isize,
                b.as_ptr(),
                bstr[1] as isize,
                bstr[0] as isize,
                if accum { 1.0 } else { 0.0 },
                1.0,
                false,
                false,
                false,
                $parallelism,
            )
        };
    }
    // SAFETY: the asserts keep every element the strides reach inside its buffer; the caller
    // vouches for the destination.
    unsafe {
        match kernel {
            Kernel::Portable => call!(gemm::gemm, gemm::Parallelism::Rayon(threads)),
            Kernel::Native => call!(gemm_native::gemm, gemm_native::Parallelism::Rayon(threads)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Streams;

    fn close(a: &[f32], b: &[f32], what: &str) {
        assert_eq!(a.len(), b.len(), "{what}");
        let scale = a.iter().fold(1e-6f32, |m, x| m.max(x.abs()));
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= 1e-4 * scale, "{what}[{i}]: {x} vs {y}");
        }
    }

    /// The native kernel computes the portable kernel's network, outputs and every gradient,
    /// within float rounding (on a CPU without AVX-512F through gemm 0.19's FMA fallback): the
    /// arguments reach either crate's `gemm` alike, strides and accumulation included.
    #[test]
    fn both_kernels_compute_the_same_network_within_rounding() {
        let arch = Arch {
            inputs: vec![10, 2],
            hidden: vec![40, 30],
            output: 1,
        };
        let portable = Mlp::new(arch, Output::Linear, &mut Streams::new(3, "kernels").get(0));
        let native = portable.clone().on(Kernel::Native);
        let rows = 37;
        let mut rng = Streams::new(3, "kernels.inputs").get(0);
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect() };
        let (s, a) = (draw(rows * 10), draw(rows * 2));
        let parts: [&[f32]; 2] = [&s, &a];
        let wants = Wants {
            params: true,
            input: Some(1),
        };
        let (tp, tn) = (
            portable.forward_traced(&parts, rows),
            native.forward_traced(&parts, rows),
        );
        close(tp.output(), tn.output(), "output");
        let grad_out = draw(rows);
        let gp = portable.backward(&parts, &tp, &grad_out, wants);
        let gn = native.backward(&parts, &tn, &grad_out, wants);
        for (i, (p, n)) in gp.params.iter().zip(&gn.params).enumerate() {
            close(p, n, &format!("parameter {i}'s gradient"));
        }
        close(
            gp.input.as_deref().unwrap(),
            gn.input.as_deref().unwrap(),
            "the action's gradient",
        );
    }

    /// The native kernel is refused exactly where the CPU lacks AVX-512F; the portable one
    /// never.
    #[test]
    fn the_native_kernel_is_refused_without_avx512f() {
        assert_eq!(Kernel::Portable.unavailable(), None);
        match Kernel::Native.unavailable() {
            Some(reason) => {
                assert!(!has_avx512f());
                assert!(reason.contains("AVX-512F"), "{reason}");
            }
            None => assert!(has_avx512f()),
        }
    }
}
