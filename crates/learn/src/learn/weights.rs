//! Tensor files in the safetensors format: networks (final actors and critics) and training
//! checkpoints. Written through `io::write_atomic`; read back checking every tensor's type and
//! shape against the network it goes into.
//!
//! Each file carries one metadata entry, `repro`, a YAML document (a single entry keeps the
//! header's bytes independent of hash-map order, so equal contents give equal files).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use safetensors::tensor::{Dtype, SafeTensors, TensorView};

use crate::env::{EnvConfig, Task, WorldOverlay};
use crate::learn::nn::{Arch, Mlp, Output};

#[derive(Debug, thiserror::Error)]
pub enum WeightsError {
    #[error("{}: {message}", file.display())]
    Invalid { file: PathBuf, message: String },
    #[error("{}", file.display())]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
}

impl WeightsError {
    pub fn invalid(file: &Path, message: impl Into<String>) -> Self {
        Self::Invalid {
            file: file.to_path_buf(),
            message: message.into(),
        }
    }
}

/// Named raw tensors collected for one file.
#[derive(Default)]
pub struct TensorFile {
    tensors: Vec<(String, Dtype, Vec<usize>, Vec<u8>)>,
}

impl TensorFile {
    pub fn f32(&mut self, name: impl Into<String>, shape: Vec<usize>, data: &[f32]) {
        let bytes = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.tensors.push((name.into(), Dtype::F32, shape, bytes));
    }

    pub fn f64(&mut self, name: impl Into<String>, data: &[f64]) {
        let bytes = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.tensors
            .push((name.into(), Dtype::F64, vec![data.len()], bytes));
    }

    pub fn u64(&mut self, name: impl Into<String>, data: &[u64]) {
        let bytes = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.tensors
            .push((name.into(), Dtype::U64, vec![data.len()], bytes));
    }

    pub fn u8(&mut self, name: impl Into<String>, data: &[u8]) {
        self.tensors
            .push((name.into(), Dtype::U8, vec![data.len()], data.to_vec()));
    }

    /// Every parameter of `net` under `prefix/`.
    pub fn network(&mut self, prefix: &str, net: &Mlp) {
        for (name, p) in net.params() {
            self.f32(format!("{prefix}{name}"), p.dims.clone(), &p.values);
        }
    }

    /// The file's bytes with `metadata` as the `repro` entry.
    pub fn to_bytes(&self, metadata: &str) -> Vec<u8> {
        let views: Vec<(String, TensorView)> = self
            .tensors
            .iter()
            .map(|(name, dtype, shape, bytes)| {
                let view = TensorView::new(*dtype, shape.clone(), bytes)
                    .expect("tensor bytes match their shape");
                (name.clone(), view)
            })
            .collect();
        let info = Some(HashMap::from([("repro".to_string(), metadata.to_string())]));
        safetensors::tensor::serialize(views, &info).expect("serializable tensors")
    }

    pub fn save(&self, path: &Path, metadata: &str) -> Result<(), WeightsError> {
        crate::io::write_atomic(path, &self.to_bytes(metadata)).map_err(|source| WeightsError::Io {
            file: path.to_path_buf(),
            source,
        })
    }
}

/// A parsed tensor file.
pub struct Loaded<'a> {
    pub file: &'a Path,
    pub tensors: SafeTensors<'a>,
    metadata: Option<String>,
}

/// The `repro` metadata entry of the safetensors file at `path`, read from its header alone
/// (the tensors after it are never read); `None` if there is no such file or entry.
pub fn header_metadata(path: &Path) -> Option<String> {
    use std::io::Read as _;
    crate::io::check_regular(path).ok()?;
    let mut file = std::fs::File::open(path).ok()?;
    let mut len = [0u8; 8];
    file.read_exact(&mut len).ok()?;
    // safetensors bounds its header at 100 MB; ours are a few KB.
    let n = usize::try_from(u64::from_le_bytes(len))
        .ok()?
        .min(100_000_000);
    let mut header = Vec::new();
    file.take(n as u64).read_to_end(&mut header).ok()?;
    // safetensors' own reader wants the tensors' bytes after the header (it checks their
    // length), so a header alone never parsed and every checkpoint read as none. The header is
    // JSON, which YAML reads.
    let header: serde_yaml::Value = serde_yaml::from_slice(&header).ok()?;
    header
        .get("__metadata__")?
        .get("repro")?
        .as_str()
        .map(str::to_string)
}

/// The first key the JSON object `header` names twice at its top level (a tensor or
/// `__metadata__`): a JSON parser keeps one of them silently, so a file that names a tensor
/// twice could mean two different networks. A scan of strings and nesting, no parse.
fn repeated_key(header: &[u8]) -> Option<String> {
    let mut keys = std::collections::BTreeSet::new();
    let (mut depth, mut i) = (0usize, 0usize);
    while i < header.len() {
        match header[i] {
            b'{' | b'[' => depth += 1,
            b'}' | b']' => depth = depth.saturating_sub(1),
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < header.len() && header[i] != b'"' {
                    i += if header[i] == b'\\' { 2 } else { 1 };
                }
                let text = &header[start..i.min(header.len())];
                let after = header[(i + 1).min(header.len())..]
                    .iter()
                    .find(|b| !b.is_ascii_whitespace());
                if depth == 1 && after == Some(&b':') {
                    let key = String::from_utf8_lossy(text).into_owned();
                    if !keys.insert(key.clone()) {
                        return Some(key);
                    }
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

impl<'a> Loaded<'a> {
    pub fn parse(file: &'a Path, bytes: &'a [u8]) -> Result<Self, WeightsError> {
        let bad = |e| WeightsError::invalid(file, format!("not a safetensors file: {e:?}"));
        let header = bytes
            .get(..8)
            .and_then(|n| usize::try_from(u64::from_le_bytes(n.try_into().ok()?)).ok())
            .and_then(|n| bytes.get(8..8usize.checked_add(n)?));
        if let Some(key) = header.and_then(repeated_key) {
            return Err(WeightsError::invalid(
                file,
                format!("its header names `{key}` twice"),
            ));
        }
        let tensors = SafeTensors::deserialize(bytes).map_err(bad)?;
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(bad)?;
        let metadata = header
            .metadata()
            .as_ref()
            .and_then(|m| m.get("repro"))
            .cloned();
        Ok(Self {
            file,
            tensors,
            metadata,
        })
    }

    /// The `repro` metadata entry (YAML, bounded in size and depth before anyone parses it).
    pub fn metadata(&self) -> Result<&str, WeightsError> {
        let text = self
            .metadata
            .as_deref()
            .ok_or_else(|| WeightsError::invalid(self.file, "no `repro` metadata entry"))?;
        crate::io::check_yaml_bounds(text)
            .map_err(|m| WeightsError::invalid(self.file, format!("metadata: {m}")))?;
        Ok(text)
    }

    fn raw(&self, name: &str, dtype: Dtype) -> Result<&[u8], WeightsError> {
        let t = self
            .tensors
            .tensor(name)
            .map_err(|_| WeightsError::invalid(self.file, format!("missing tensor `{name}`")))?;
        if t.dtype() != dtype {
            return Err(WeightsError::invalid(
                self.file,
                format!("tensor `{name}` is {:?}, expected {dtype:?}", t.dtype()),
            ));
        }
        Ok(t.data())
    }

    /// The tensor `name` of `dtype`, decoded `N` little-endian bytes at a time.
    fn decode<const N: usize, T>(
        &self,
        name: &str,
        dtype: Dtype,
        from_le: fn([u8; N]) -> T,
    ) -> Result<Vec<T>, WeightsError> {
        let raw = self.raw(name, dtype)?;
        Ok(raw
            .chunks_exact(N)
            .map(|b| from_le(b.try_into().expect("chunks of N bytes")))
            .collect())
    }

    pub fn f32(&self, name: &str) -> Result<Vec<f32>, WeightsError> {
        self.decode(name, Dtype::F32, f32::from_le_bytes)
    }

    pub fn f64(&self, name: &str) -> Result<Vec<f64>, WeightsError> {
        self.decode(name, Dtype::F64, f64::from_le_bytes)
    }

    pub fn u64(&self, name: &str) -> Result<Vec<u64>, WeightsError> {
        self.decode(name, Dtype::U64, u64::from_le_bytes)
    }

    pub fn u8(&self, name: &str) -> Result<Vec<u8>, WeightsError> {
        Ok(self.raw(name, Dtype::U8)?.to_vec())
    }

    /// Loads every parameter of `net` from `prefix/…`; a missing tensor, one of another type or
    /// shape, or one holding a value that is not finite, is an error naming it.
    pub fn load_network(&self, prefix: &str, net: &mut Mlp) -> Result<(), WeightsError> {
        let names: Vec<String> = net.params().into_iter().map(|(n, _)| n).collect();
        for (name, p) in names.iter().zip(net.params_mut()) {
            let key = format!("{prefix}{name}");
            let values = self.f32(&key)?; // missing or not f32: an error naming it
            let shape = self
                .tensors
                .tensor(&key)
                .expect("read above")
                .shape()
                .to_vec();
            if shape != p.dims {
                return Err(WeightsError::invalid(
                    self.file,
                    format!(
                        "tensor `{key}` has shape {shape:?}, the network needs {:?}",
                        p.dims
                    ),
                ));
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(WeightsError::invalid(
                    self.file,
                    format!(
                        "tensor `{key}` holds {} at index {i}: a network's weights are finite",
                        values[i]
                    ),
                ));
            }
            p.values = values;
        }
        Ok(())
    }
}

/// What an actor file says about its network.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActorInfo {
    /// The task it was trained on; its observation decides the input.
    pub task: Task,
    pub obs_dim: usize,
    pub hidden: Vec<usize>,
    /// The settings of the world it was trained in that change its inputs or how its actions
    /// move the UAV (`WorldOverlay::inputs`: d_target's and d_obs's ranges, Δt), where they
    /// depart from SPEC's; a setting at SPEC's value is absent, as in files made before it
    /// existed.
    #[serde(flatten)]
    pub world: WorldOverlay,
    /// The id of the run that made it (the sha256 of its `spec.yaml`), where recorded: a
    /// peer's actor (`repro peers`) records it, so that its store can refuse an actor moved
    /// from another run's folder. Absent in the files `repro train` writes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_by: Option<String>,
}

impl ActorInfo {
    /// The description of an actor of `task` with `hidden` widths trained in `world`.
    pub fn new(task: Task, hidden: Vec<usize>, world: &EnvConfig) -> Self {
        Self {
            task,
            obs_dim: task.obs_dim(),
            hidden,
            world: WorldOverlay::departures(&world.for_task(task)).recorded(),
            made_by: None,
        }
    }
}

/// Writes an actor with its description.
pub fn save_actor(path: &Path, net: &Mlp, info: &ActorInfo) -> Result<(), WeightsError> {
    let mut f = TensorFile::default();
    f.network("", net);
    let meta = serde_yaml::to_string(info).expect("serializable");
    f.save(path, &meta)
}

/// A weights file's bytes (a regular file, bounded).
fn read_file(path: &Path) -> Result<Vec<u8>, WeightsError> {
    crate::io::read_regular(path, crate::io::MAX_INPUT_BYTES).map_err(|source| WeightsError::Io {
        file: path.to_path_buf(),
        source,
    })
}

/// An actor's network of zeros, to be loaded into: `obs_dim` inputs, `hidden`, two tanh outputs.
fn actor_net(obs_dim: usize, hidden: &[usize]) -> Mlp {
    let arch = Arch {
        inputs: vec![obs_dim],
        hidden: hidden.to_vec(),
        output: 2,
    };
    Mlp::zeros(arch, Output::Tanh)
}

/// The actor network of another library's learner (`python/peers/`) from a safetensors file of
/// its layers alone, in repro's names and layout (`l{i}.weight` [out, in], `l{i}.bias`; no
/// metadata): ReLU between them and tanh last, as every actor here; shaped for `task`'s
/// observation and `hidden`, every tensor finite, and no tensor besides them.
pub fn load_peer_actor(path: &Path, task: Task, hidden: &[usize]) -> Result<Mlp, WeightsError> {
    let bytes = read_file(path)?;
    let loaded = Loaded::parse(path, &bytes)?;
    let mut net = actor_net(task.obs_dim(), hidden);
    let wanted = net.params().len();
    if loaded.tensors.len() != wanted {
        return Err(WeightsError::invalid(
            path,
            format!(
                "{} tensors; an actor of {hidden:?} hidden units has {wanted} (l0.weight, l0.bias, …)",
                loaded.tensors.len()
            ),
        ));
    }
    loaded.load_network("", &mut net)?;
    Ok(net)
}

/// Reads an actor written by `save_actor`.
pub fn load_actor(path: &Path) -> Result<(Mlp, ActorInfo), WeightsError> {
    let bytes = read_file(path)?;
    let loaded = Loaded::parse(path, &bytes)?;
    // A run's critics file has the actor's metadata but other tensors: say what it is.
    if loaded.tensors.tensor("critic0/l0.bias").is_ok() {
        return Err(WeightsError::invalid(
            path,
            "this is a critics file, not an actor; the run's actor is actor.safetensors beside it",
        ));
    }
    let info: ActorInfo = serde_yaml::from_str(loaded.metadata()?)
        .map_err(|e| WeightsError::invalid(path, format!("metadata: {e}")))?;
    crate::learn::agent::check_hidden(&info.hidden)
        .map_err(|m| WeightsError::invalid(path, format!("metadata: hidden: {m}")))?;
    if info.task == crate::env::Task::WholePeriod {
        return Err(WeightsError::invalid(
            path,
            "metadata: task whole_period is evaluation only; no actor is trained on it",
        ));
    }
    if info.obs_dim != info.task.obs_dim() {
        return Err(WeightsError::invalid(
            path,
            format!(
                "obs_dim {} does not match task {}",
                info.obs_dim,
                info.task.name()
            ),
        ));
    }
    let mut net = actor_net(info.obs_dim, &info.hidden);
    loaded.load_network("", &mut net)?;
    Ok((net, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Streams;

    #[test]
    fn actor_round_trip_and_wrong_shape() {
        let dir = crate::io::TempDir::new();
        let arch = Arch {
            inputs: vec![10],
            hidden: vec![16, 8],
            output: 2,
        };
        let net = Mlp::new(arch, Output::Tanh, &mut Streams::new(0, "w").get(0));
        let info = ActorInfo::new(Task::Tracking, vec![16, 8], &EnvConfig::default());
        let path = dir.path().join("actor.safetensors");
        save_actor(&path, &net, &info).unwrap();
        let (back, back_info) = load_actor(&path).unwrap();
        assert_eq!(back_info, info);
        for ((_, a), (_, b)) in net.params().iter().zip(back.params()) {
            assert_eq!(a.values, b.values);
        }
        // Equal contents, equal bytes.
        let again = dir.path().join("again.safetensors");
        save_actor(&again, &back, &info).unwrap();
        assert_eq!(
            std::fs::read(&path).unwrap(),
            std::fs::read(&again).unwrap()
        );
        // A file whose description does not match its tensors.
        let lying = ActorInfo {
            hidden: vec![32, 8],
            ..info
        };
        let bad = dir.path().join("bad.safetensors");
        save_actor(&bad, &net, &lying).unwrap();
        let err = load_actor(&bad).err().unwrap().to_string();
        assert!(
            err.contains("bad.safetensors: tensor `l0.weight` has shape [16, 10], the network needs [32, 10]"),
            "{err}"
        );
        std::fs::write(&bad, b"not a tensor file").unwrap();
        assert!(load_actor(&bad)
            .err()
            .unwrap()
            .to_string()
            .contains("not a safetensors file"));
    }

    /// The header alone gives the metadata entry (a checkpoint's step count is read so).
    #[test]
    fn the_metadata_is_read_from_the_header_alone() {
        let (arch, info) = small_tracking_actor();
        let net = Mlp::new(arch, Output::Tanh, &mut Streams::new(0, "w").get(0));
        let dir = crate::io::TempDir::new();
        let file = dir.path().join("a.safetensors");
        save_actor(&file, &net, &info).unwrap();
        let meta = header_metadata(&file).expect("a metadata entry");
        assert_eq!(meta, serde_yaml::to_string(&info).unwrap());
    }

    /// The description's YAML is the one actor files have always held (the committed
    /// reference's tracking and search actors): the world settings are its last keys, and only
    /// those that change the actor's inputs, where they depart from SPEC's.
    #[test]
    fn a_description_writes_the_bytes_committed_actors_hold() {
        let world = WorldOverlay {
            proximity_unit: Some(200.0),
            target_offset_range: Some(25.0),
            obstacle_offset_range: Some(50.0),
            ..Default::default()
        }
        .config();
        let yaml =
            |task| serde_yaml::to_string(&ActorInfo::new(task, vec![64, 64], &world)).unwrap();
        // The unit of r_pro too since issue 48 (committed reference actors, written before,
        // hold the inputs alone, and are read as they are).
        assert_eq!(
            yaml(Task::Tracking),
            "task: tracking\nobs_dim: 10\nhidden:\n- 64\n- 64\nproximity_unit: 200.0\ntarget_offset_range: 25.0\nobstacle_offset_range: 50.0\n"
        );
        let committed = "task: tracking\nobs_dim: 10\nhidden:\n- 64\n- 64\ntarget_offset_range: 25.0\nobstacle_offset_range: 50.0\n";
        assert!(serde_yaml::from_str::<ActorInfo>(committed).is_ok());
        assert_eq!(
            yaml(Task::Search),
            "task: search\nobs_dim: 6\nhidden:\n- 64\n- 64\nobstacle_offset_range: 50.0\n"
        );
        let at_dt = WorldOverlay {
            dt: Some(0.125),
            ..Default::default()
        }
        .config();
        let info = ActorInfo::new(Task::Tracking, vec![4], &at_dt);
        let text = serde_yaml::to_string(&info).unwrap();
        assert_eq!(
            text,
            "task: tracking\nobs_dim: 10\nhidden:\n- 4\ndt: 0.125\n"
        );
        assert_eq!(serde_yaml::from_str::<ActorInfo>(&text).unwrap(), info);
        let unknown = serde_yaml::from_str::<ActorInfo>(&format!("{text}colour: red\n"));
        assert!(unknown.unwrap_err().to_string().contains("colour"));
    }

    /// A 10-4-2 tracking actor's layer sizes and description.
    fn small_tracking_actor() -> (Arch, ActorInfo) {
        let info = ActorInfo::new(Task::Tracking, vec![4], &EnvConfig::default());
        let arch = Arch {
            inputs: vec![10],
            hidden: vec![4],
            output: 2,
        };
        (arch, info)
    }

    /// Issue 24, item 13: a header that names a tensor twice is refused, naming it.
    #[test]
    fn a_header_naming_a_tensor_twice_is_refused() {
        assert_eq!(repeated_key(br#"{"a": {"x": [1]}, "b": {"a": 2}}"#), None);
        assert_eq!(
            repeated_key(br#"{"a": {"s": "}\"{"}, "a" : {}}"#),
            Some("a".into())
        );
        let dir = crate::io::TempDir::new();
        let (arch, info) = small_tracking_actor();
        let net = Mlp::new(arch, Output::Tanh, &mut Streams::new(0, "w").get(0));
        let path = dir.path().join("actor.safetensors");
        save_actor(&path, &net, &info).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
        let header = std::str::from_utf8(&bytes[8..8 + n]).unwrap();
        // Rename the second tensor to the first's name: same length, so offsets stay.
        let twice = header.replacen("\"l0.bias\"", "\"l1.bias\"", 1);
        assert_ne!(twice, header);
        let mut file = bytes[..8].to_vec();
        file.extend_from_slice(twice.as_bytes());
        file.extend_from_slice(&bytes[8 + n..]);
        std::fs::write(&path, file).unwrap();
        let err = load_actor(&path).err().unwrap().to_string();
        assert!(err.contains("its header names `l1.bias` twice"), "{err}");
    }

    /// Issue 24, item 7: a weight that is not finite is refused on load, by tensor.
    #[test]
    fn a_non_finite_weight_is_refused_by_name() {
        let dir = crate::io::TempDir::new();
        let (arch, info) = small_tracking_actor();
        for (tensor, value) in [(0, f32::NAN), (3, f32::INFINITY)] {
            let mut net = Mlp::new(arch.clone(), Output::Tanh, &mut Streams::new(0, "w").get(0));
            let name = net.params()[tensor].0.clone();
            net.params_mut()[tensor].values[1] = value;
            let path = dir.path().join("actor.safetensors");
            save_actor(&path, &net, &info).unwrap();
            let err = load_actor(&path).err().unwrap().to_string();
            assert!(
                err.contains(&format!("tensor `{name}` holds {value} at index 1")),
                "{err}"
            );
        }
    }
}
