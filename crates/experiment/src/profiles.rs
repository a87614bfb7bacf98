//! Profiles, declared once (`experiments/profiles/profiles.yaml`), and the bands of their
//! checked cells, kept as data beside them (`experiments/profiles/bands/<profile>.yaml`).
//!
//! A profile is the paper profile's settings with its departures, field by field. `paper`,
//! `reference` and `smoke` run on every paper item; an optional profile names the `items` it
//! runs on. A manifest is composed with them when it is loaded (`ManifestFile::compose`): the
//! resolved manifest carries each profile that runs on its item, so everything downstream reads
//! one value whatever file it was written in.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::settings::{Evaluation, Seeds, Training};
use crate::vocabulary::{check_item, Metric, Row};
use crate::InputError;
use repro_sim::env::WorldOverlay;

/// The profiles that run on every item; `experiments/profiles/profiles.yaml` declares them and any
/// optional ones.
pub const PROFILES: [&str; 3] = ["paper", "reference", "smoke"];

/// What a profile changes: one entry of `experiments/profiles/profiles.yaml`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// The paper items an optional profile runs on (`[Table 5, Table 6, Figure 8]`); `paper`,
    /// `reference` and `smoke` run on every item and name none.
    pub items: Option<Vec<String>>,
    /// A profile declared above whose training, evaluation, world and seeds this one's are
    /// written over, field by field (its items, `why` and `chosen_on_seeds` are its own): the
    /// reference world is written once. Resolved when the file is read; nothing downstream
    /// sees it.
    #[serde(default, skip_serializing)]
    pub extends: Option<String>,
    #[serde(default)]
    pub training: Training,
    #[serde(default)]
    pub evaluation: Evaluation,
    /// Departures from SPEC's world.
    #[serde(default)]
    pub world: WorldOverlay,
    /// Training seeds: one list for every algorithm, or one per algorithm (`{ddpg3c: [0, 1],
    /// td3: [0]}`), which must then name every algorithm the manifest needs and no other.
    pub seeds: Option<Seeds>,
    /// Why the profile departs from the paper, where it does.
    pub why: Option<String>,
    /// The training seeds its settings were chosen on (the learning study's): the report also
    /// decides every claim without them, so that a verdict does not rest on the seeds that
    /// picked the settings.
    pub chosen_on_seeds: Option<Vec<u64>>,
}

/// The bands of one profile: by paper item (`table6`), row and metric, `[low, high]`.
pub type ProfileBands = BTreeMap<String, BTreeMap<Row, BTreeMap<Metric, [f64; 2]>>>;

/// Every declared profile, in the file's order, and their bands.
#[derive(Clone, Debug, PartialEq)]
pub struct Profiles {
    /// The file they were read from, named in errors.
    pub file: PathBuf,
    declared: Vec<(String, Profile)>,
    /// Bands by profile; a profile without a bands file checks no cell.
    pub bands: BTreeMap<String, ProfileBands>,
    /// The folder of the bands files, named in errors.
    pub bands_dir: PathBuf,
}

/// The profiles file, from the manifests' folder (a folder of its own, so that
/// `experiments/*.yaml` names the manifests only).
pub const FILE: &str = "profiles/profiles.yaml";
/// The folder of the bands files, beside the profiles file (`profiles/bands` from the
/// manifests' folder).
const BANDS_LEAF: &str = "bands";

impl Profiles {
    /// The profiles of the manifests in `experiments`: its `profiles/profiles.yaml` and
    /// `profiles/bands/`.
    pub fn load(experiments: &Path) -> Result<Self, InputError> {
        let file = experiments.join(FILE);
        let text = crate::read_yaml(&file, "profiles file")?;
        // `parse` places the bands folder beside the file (`profiles/bands/`).
        let mut profiles = Self::parse(&text, &file)?;
        let names: Vec<String> = profiles.names().map(String::from).collect();
        for name in names {
            let path = profiles.bands_dir.join(format!("{name}.yaml"));
            if path.is_file() {
                let text = crate::read_yaml(&path, "bands file")?;
                profiles.add_bands(name.clone(), &text, &path)?;
                // Every item a bands file names is a manifest's: a misspelt one would check
                // nothing (issue 47: `tabel6:` dropped Table 6's cells from `repro check`).
                if let Some(item) = profiles.bands[&name].keys().find(|i| !is_item_stem(i)) {
                    return Err(InputError::Invalid {
                        file: path,
                        field: item.clone(),
                        message: "not a paper item: a band names its item as `table6` or \
                                  `figure8` (the item's name in lower case, without the space)"
                            .into(),
                    });
                }
            }
        }
        profiles.check_bands_dir()?;
        Ok(profiles)
    }

    /// Parses and validates a profiles file's `text` (no bands); `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, InputError> {
        let parse = |message: String| InputError::Parse {
            file: file.to_path_buf(),
            message,
        };
        repro_io::check_yaml_text(text).map_err(parse)?;
        let Ordered(mut declared) = serde_yaml::from_str(text).map_err(|e| parse(e.to_string()))?;
        extend(&mut declared).map_err(|(field, message)| InputError::Invalid {
            file: file.to_path_buf(),
            field,
            message,
        })?;
        let profiles = Self {
            file: file.to_path_buf(),
            declared,
            bands: BTreeMap::new(),
            bands_dir: file.parent().unwrap_or(Path::new("")).join(BANDS_LEAF),
        };
        profiles
            .validate()
            .map_err(|(field, message)| InputError::Invalid {
                file: file.to_path_buf(),
                field,
                message,
            })?;
        Ok(profiles)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        for (i, (name, p)) in self.declared.iter().enumerate() {
            check_name(name).map_err(|m| (name.clone(), m))?;
            if self.declared[..i].iter().any(|(n, _)| n == name) {
                return err(name, "declared twice".into());
            }
            let required = PROFILES.contains(&name.as_str());
            match (&p.items, required) {
                (Some(_), true) => {
                    return err(
                        &format!("{name}.items"),
                        "runs on every item (paper, reference and smoke always do)".into(),
                    )
                }
                (None, false) => {
                    return err(
                        &format!("{name}.items"),
                        "an optional profile names the paper items it runs on".into(),
                    )
                }
                (Some(items), false) => {
                    if items.is_empty() {
                        return err(&format!("{name}.items"), "names no item".into());
                    }
                    for (j, item) in items.iter().enumerate() {
                        check_item(item).map_err(|m| (format!("{name}.items[{j}]"), m))?;
                    }
                }
                (None, true) => {}
            }
            if name == "paper" && p.why.is_some() {
                return err("paper.why", "the paper profile departs from nothing".into());
            }
            p.world
                .config()
                .validate()
                .map_err(|(f, m)| (format!("{name}.world.{f}"), m))?;
            if let Some(episodes) = p.evaluation.episodes {
                repro_learn::eval::check_episodes(episodes)
                    .map_err(|e| (format!("{name}.evaluation.episodes"), e.to_string()))?;
            }
        }
        if let Some(p) = PROFILES.iter().find(|p| self.get(p).is_none()) {
            return err(p, format!("declares no `{p}` profile (every item runs it)"));
        }
        Ok(())
    }

    /// The declared profile names, in the file's order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.declared.iter().map(|(n, _)| n.as_str())
    }

    /// The optional profiles (those that name their items), in the file's order.
    pub fn optional(&self) -> impl Iterator<Item = &str> {
        self.declared
            .iter()
            .filter(|(_, p)| p.items.is_some())
            .map(|(n, _)| n.as_str())
    }

    pub fn get(&self, name: &str) -> Option<&Profile> {
        self.declared
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| p)
    }

    /// The profiles that run on `item` ("Table 6"), the paper's first.
    pub fn of_item<'a>(&'a self, item: &'a str) -> impl Iterator<Item = (&'a str, &'a Profile)> {
        self.declared
            .iter()
            .filter(move |(_, p)| p.items.as_ref().is_none_or(|i| i.iter().any(|x| x == item)))
            .map(|(n, p)| (n.as_str(), p))
    }

    /// Adds `profile`'s bands from `text` (read from `file`): each band finite and ordered.
    /// Whether each names a check of its item is the manifest's to say (`ManifestFile::compose`).
    pub fn add_bands(
        &mut self,
        profile: String,
        text: &str,
        file: &Path,
    ) -> Result<(), InputError> {
        repro_io::check_yaml_text(text).map_err(|message| InputError::Parse {
            file: file.to_path_buf(),
            message,
        })?;
        // Read with every key once at every level: a key given twice is an error, not the
        // later block silently replacing the earlier (issue 47).
        type Strict = Unique<String, Unique<Row, Unique<Metric, [f64; 2]>>>;
        let bands: ProfileBands = serde_yaml::from_str::<Option<Strict>>(text)
            .map_err(|e| InputError::Parse {
                file: file.to_path_buf(),
                message: e.to_string(),
            })?
            .map(|Unique(items)| {
                items
                    .into_iter()
                    .map(|(item, Unique(rows))| {
                        let rows = rows.into_iter().map(|(r, Unique(m))| (r, m)).collect();
                        (item, rows)
                    })
                    .collect()
            })
            .unwrap_or_default();
        for (item, rows) in &bands {
            for (row, metrics) in rows {
                for (metric, [lo, hi]) in metrics {
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(InputError::Invalid {
                            file: file.to_path_buf(),
                            field: format!("{item}.{row}.{}", metric.name()),
                            message: format!("[{lo}, {hi}] is not a band"),
                        });
                    }
                }
            }
        }
        self.bands.insert(profile, bands);
        Ok(())
    }

    /// Every file of the bands folder is a declared profile's: a misspelt one would check
    /// nothing, silently.
    fn check_bands_dir(&self) -> Result<(), InputError> {
        let Ok(entries) = std::fs::read_dir(&self.bands_dir) else {
            return Ok(());
        };
        let mut names: Vec<PathBuf> = entries.filter_map(|e| Some(e.ok()?.path())).collect();
        names.sort();
        for path in names {
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            let yaml = path.extension().is_some_and(|e| e == "yaml");
            if !yaml || self.get(stem).is_none() {
                return Err(InputError::Invalid {
                    file: path.clone(),
                    field: "(file name)".into(),
                    message: format!(
                        "not the bands of a profile {} declares (<profile>.yaml)",
                        self.file.display()
                    ),
                });
            }
        }
        Ok(())
    }

    /// The bands of `profile` for `item` (`table6`).
    pub fn bands_of(
        &self,
        profile: &str,
        item: &str,
    ) -> Option<&BTreeMap<Row, BTreeMap<Metric, [f64; 2]>>> {
        self.bands.get(profile)?.get(item)
    }

    /// The bands file of `profile`, named in errors.
    pub fn bands_file(&self, profile: &str) -> PathBuf {
        self.bands_dir.join(format!("{profile}.yaml"))
    }
}

/// The profiles in the file's order (the report shows the optional ones in it), read in one
/// pass so that serde's errors keep their path, line and column.
struct Ordered(Vec<(String, Profile)>);

/// A mapping read with each key at most once (serde's maps keep the last of a repeated key).
struct Unique<K, V>(BTreeMap<K, V>);

impl<'de, K, V> serde::Deserialize<'de> for Unique<K, V>
where
    K: serde::Deserialize<'de> + serde::Serialize + Ord,
    V: serde::Deserialize<'de>,
{
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor<K, V>(std::marker::PhantomData<(K, V)>);
        impl<'de, K, V> serde::de::Visitor<'de> for Visitor<K, V>
        where
            K: serde::Deserialize<'de> + serde::Serialize + Ord,
            V: serde::Deserialize<'de>,
        {
            type Value = Unique<K, V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mapping with each key once")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Unique<K, V>, A::Error> {
                let mut out = BTreeMap::new();
                while let Some((k, v)) = map.next_entry::<K, V>()? {
                    if out.contains_key(&k) {
                        let name = serde_yaml::to_string(&k).unwrap_or_default();
                        return Err(serde::de::Error::custom(format!(
                            "`{}` is given twice",
                            name.trim()
                        )));
                    }
                    out.insert(k, v);
                }
                Ok(Unique(out))
            }
        }
        d.deserialize_map(Visitor(std::marker::PhantomData))
    }
}

impl<'de> serde::Deserialize<'de> for Ordered {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mapping from a profile's name to its settings")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Ordered, A::Error> {
                let mut declared = Vec::new();
                while let Some(entry) = map.next_entry::<String, Profile>()? {
                    declared.push(entry);
                }
                Ok(Ordered(declared))
            }
        }
        d.deserialize_map(Visitor)
    }
}

/// Each profile that `extends` another written over it, in the file's order: the one it
/// extends is declared above it (so resolved already, and no chain is a cycle).
fn extend(declared: &mut [(String, Profile)]) -> Result<(), (String, String)> {
    for i in 0..declared.len() {
        let (name, profile) = &declared[i];
        let Some(base) = &profile.extends else {
            continue;
        };
        let Some((_, base)) = declared[..i].iter().find(|(n, _)| n == base) else {
            let message = if base == name {
                "a profile extends another, not itself".to_string()
            } else if declared.iter().any(|(n, _)| n == base) {
                format!("`{base}` is declared below `{name}`: a profile extends one above it")
            } else {
                format!("no profile `{base}` is declared")
            };
            return Err((format!("{name}.extends"), message));
        };
        let resolved = Profile {
            extends: None,
            training: profile.training.over(&base.training),
            evaluation: profile.evaluation.over(&base.evaluation),
            world: profile.world.over(&base.world),
            seeds: profile.seeds.clone().or_else(|| base.seeds.clone()),
            ..profile.clone()
        };
        declared[i].1 = resolved;
    }
    Ok(())
}

/// Whether `key` is a paper item's stem (`ItemRef::stem`): `table` or `figure` and a number.
fn is_item_stem(key: &str) -> bool {
    ["table", "figure"].iter().any(|kind| {
        key.strip_prefix(kind)
            .is_some_and(|n| !n.is_empty() && n.len() <= 4 && n.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// Folders of `results/` that are not stores.
const RESERVED: [&str; 1] = ["study"];

/// A profile's name names a folder of the store (`results/<profile>/`): lower-case letters,
/// digits and `-`, nothing a path could make more of.
pub fn check_name(name: &str) -> Result<(), String> {
    let word = name
        .bytes()
        .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
    if name.is_empty() || !word || name.starts_with('-') || name.len() > 40 {
        return Err(format!(
            "{name:?}: a profile's name is lower-case letters, digits and `-`, at most 40 \
             (a folder of the store)"
        ));
    }
    // `results/study/` holds the learning study's rows and figures (a profile of that name put
    // its store inside it; issue 47).
    if RESERVED.contains(&name) {
        return Err(format!(
            "{name:?}: results/{name}/ is the learning study's folder, not a store: name the \
             profile otherwise"
        ));
    }
    Ok(())
}
