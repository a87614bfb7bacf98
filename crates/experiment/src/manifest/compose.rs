//! A manifest as written (`ManifestFile`) composed with the profiles that run on its item and
//! their bands (`experiment::profiles`): the `Manifest` that `Manifest::load` hands everything
//! downstream.

use super::*;

impl ManifestFile {
    /// The manifest as written, with the paper profile's settings under its own, each profile
    /// that runs on its item, and their bands of its checks.
    pub(super) fn compose(
        self,
        file: &Path,
        profiles: &Profiles,
    ) -> Result<Manifest, ManifestError> {
        check_item(&self.reproduces.paper).map_err(|message| ManifestError::Invalid {
            file: file.to_path_buf(),
            field: "reproduces.paper".into(),
            message,
        })?;
        let paper = profiles.get("paper").cloned().unwrap_or_default();
        let seeds = match (&self.seeds, paper.seeds) {
            (Some(own), _) => own.clone(),
            (None, Some(Seeds::All(seeds))) => seeds,
            (None, _) => Vec::new(),
        };
        let mut composed = BTreeMap::new();
        for (name, declared) in profiles.of_item(&self.reproduces.paper) {
            // The paper profile's settings are the manifest's own fields, under every overlay.
            let mut p = if name == "paper" {
                Profile {
                    seeds: declared.seeds.clone(),
                    ..Profile::default()
                }
            } else {
                declared.clone()
            };
            if let Some(own) = &self.seeds {
                p.seeds = Some(Seeds::All(own.clone()));
            }
            composed.insert(name.to_string(), p);
        }
        let checks = self
            .checks
            .into_iter()
            .map(|c| Check {
                row: c.row,
                metric: c.metric,
                paper: c.paper,
                bands: BTreeMap::new(),
            })
            .collect();
        let mut m = Manifest {
            reproduces: self.reproduces,
            needs: self.needs,
            training: paper.training,
            evaluation: self.evaluation.over(&paper.evaluation),
            world: paper.world,
            seeds,
            profiles: composed,
            checks,
            faults: self.faults,
            scenarios: self.scenarios,
            whole_period: self.whole_period,
            claims: self.claims,
            scripted: self.scripted,
        };
        m.compose_bands(file, profiles)?;
        Ok(m)
    }
}

impl Manifest {
    /// Each profile's bands of this item's checked cells, from its bands file; a band of a cell
    /// the item does not check, or of a profile that does not run on it, is an error there.
    fn compose_bands(&mut self, file: &Path, profiles: &Profiles) -> Result<(), ManifestError> {
        let stem = self.reproduces.stem();
        for (profile, bands) in &profiles.bands {
            let Some(rows) = bands.get(&stem) else {
                continue;
            };
            let invalid = |field: String, message: String| ManifestError::Invalid {
                file: profiles.bands_file(profile),
                field,
                message,
            };
            if !self.defines(profile) {
                return Err(invalid(
                    stem.clone(),
                    format!(
                        "profile `{profile}` does not run on {} (its items in {})",
                        self.reproduces.paper,
                        profiles.file.display()
                    ),
                ));
            }
            for (row, metrics) in rows {
                for (metric, band) in metrics {
                    let check = self
                        .checks
                        .iter_mut()
                        .find(|c| c.row == *row && c.metric == *metric)
                        .ok_or_else(|| {
                            invalid(
                                format!("{stem}.{row}.{}", metric.name()),
                                format!("{} checks no such cell", file.display()),
                            )
                        })?;
                    check.bands.insert(profile.clone(), *band);
                }
            }
        }
        Ok(())
    }
}

/// serde's message for a field that moved out of manifests, with where it lives now.
pub(super) fn with_hint(message: String) -> String {
    let moved = ["training", "world", "profiles", "bands"]
        .iter()
        .any(|f| message.contains(&format!("unknown field `{f}`")));
    if moved {
        format!(
            "{message} (profiles and their training, world and seeds are declared once in \
             profiles/profiles.yaml beside the manifests, the bands of checked cells in \
             profiles/bands/; docs/MANIFESTS.md)"
        )
    } else {
        message
    }
}
