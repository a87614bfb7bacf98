//! Per-episode outcomes of an evaluation (issue 33): one compact Parquet file beside every
//! metrics file the store makes, one row per episode (its index, length, return, whether it
//! collided, the coverage at its end, whether it tracked, its steps to find and to track, the
//! final distance to the target), and the metrics computed from it, so that there is one source.
//! A collision ends its episode, so an episode's collision step is its length. Written
//! single-threaded with fixed settings: the same records give the same bytes.

use std::io::Cursor;
use std::path::Path;

use polars::prelude::*;

use repro_learn::eval::{EpisodeRecord, Metrics};
#[cfg(test)]
use repro_store::layout::{outcomes_beside, OUTCOMES_FILE};

/// An error of this file's reading or writing; the caller names the file (so that a message
/// names it once).
fn error(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// The Parquet bytes of `records`.
pub fn to_bytes(records: &[EpisodeRecord]) -> PolarsResult<Vec<u8>> {
    let column = |f: &dyn Fn(&EpisodeRecord) -> Option<u32>| -> Vec<Option<u32>> {
        records.iter().map(f).collect()
    };
    let mut df = df!(
        "episode" => records.iter().map(|r| r.episode).collect::<Vec<u64>>(),
        "steps" => records.iter().map(|r| r.steps).collect::<Vec<u32>>(),
        "return" => records.iter().map(|r| r.episode_return).collect::<Vec<f64>>(),
        "collided" => records.iter().map(|r| r.collided).collect::<Vec<bool>>(),
        "coverage" => records.iter().map(|r| r.coverage).collect::<Vec<f64>>(),
        "tracking_success" => records.iter().map(|r| r.tracking_success).collect::<Vec<bool>>(),
        "steps_to_find" => column(&|r| r.steps_to_find),
        "steps_to_track" => column(&|r| r.steps_to_track),
        "final_distance" => records.iter().map(|r| r.final_distance).collect::<Vec<f32>>(),
    )?;
    let mut buf = Cursor::new(Vec::new());
    ParquetWriter::new(&mut buf)
        .with_compression(ParquetCompression::Zstd(None))
        .with_statistics(StatisticsOptions::empty())
        .with_row_group_size(Some(1 << 20))
        .set_parallel(false)
        .finish(&mut df)?;
    Ok(buf.into_inner())
}

/// Writes `records` to `file` atomically.
pub fn write(file: &Path, records: &[EpisodeRecord]) -> std::io::Result<()> {
    let bytes = to_bytes(records).map_err(error)?;
    repro_io::write_atomic(file, &bytes)
}

/// The records in `file` (a regular file, bounded), refused where a column is missing or holds
/// what no evaluation writes.
pub fn read(file: &Path) -> std::io::Result<Vec<EpisodeRecord>> {
    let bytes = repro_io::read_regular(file, repro_io::MAX_INPUT_BYTES)?;
    let df = ParquetReader::new(Cursor::new(bytes))
        .finish()
        .map_err(error)?;
    let col = |name: &str| df.column(name).map_err(error);
    let u64s = |name: &str| -> std::io::Result<Vec<u64>> {
        let c = col(name)?.u64().map_err(error)?.clone();
        (0..c.len())
            .map(|i| {
                c.get(i)
                    .ok_or_else(|| error(format!("column `{name}`: an empty cell")))
            })
            .collect()
    };
    let u32s = |name: &str| -> std::io::Result<Vec<Option<u32>>> {
        let c = col(name)?.u32().map_err(error)?.clone();
        Ok((0..c.len()).map(|i| c.get(i)).collect())
    };
    let f64s = |name: &str| -> std::io::Result<Vec<f64>> {
        let c = col(name)?.f64().map_err(error)?.clone();
        (0..c.len())
            .map(|i| match c.get(i) {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(error(format!("column `{name}`: not a finite number"))),
            })
            .collect()
    };
    let f32s = |name: &str| -> std::io::Result<Vec<f32>> {
        let c = col(name)?.f32().map_err(error)?.clone();
        (0..c.len())
            .map(|i| match c.get(i) {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(error(format!("column `{name}`: not a finite number"))),
            })
            .collect()
    };
    let bools = |name: &str| -> std::io::Result<Vec<bool>> {
        let c = col(name)?.bool().map_err(error)?.clone();
        (0..c.len())
            .map(|i| {
                c.get(i)
                    .ok_or_else(|| error(format!("column `{name}`: an empty cell")))
            })
            .collect()
    };
    let (episode, steps) = (u64s("episode")?, u32s("steps")?);
    let (ret, collided, coverage) = (f64s("return")?, bools("collided")?, f64s("coverage")?);
    let (tracked, find, track) = (
        bools("tracking_success")?,
        u32s("steps_to_find")?,
        u32s("steps_to_track")?,
    );
    let distance = f32s("final_distance")?;
    (0..df.height())
        .map(|i| {
            Ok(EpisodeRecord {
                episode: episode[i],
                steps: steps[i].ok_or_else(|| error("column `steps`: an empty cell"))?,
                episode_return: ret[i],
                collided: collided[i],
                coverage: coverage[i],
                tracking_success: tracked[i],
                steps_to_find: find[i],
                steps_to_track: track[i],
                final_distance: distance[i],
            })
        })
        .collect()
}

/// Writes `records` to `file`, then the metrics of what the file holds: one source.
pub fn record(file: &Path, records: &[EpisodeRecord], seed: u64) -> std::io::Result<Metrics> {
    write(file, records)?;
    Ok(Metrics::of(&read(file)?, seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records() -> Vec<EpisodeRecord> {
        (0..300)
            .map(|i| EpisodeRecord {
                episode: i,
                steps: 1 + (i as u32 * 7) % 500,
                episode_return: (i as f64).sin() * 123.456_789,
                collided: i % 5 == 0,
                coverage: (i as f64 / 300.0).sqrt(),
                tracking_success: i % 3 == 0,
                steps_to_find: (i % 4 != 0).then_some(i as u32 % 97),
                steps_to_track: (i % 6 == 1).then_some(i as u32 % 61),
                final_distance: 0.1 * i as f32,
            })
            .collect()
    }

    /// The records come back bit for bit, their metrics are the same, and the same records give
    /// the same bytes.
    #[test]
    fn outcomes_round_trip_bit_for_bit() {
        let dir = repro_io::TempDir::new();
        let file = dir.path().join(OUTCOMES_FILE);
        let rs = records();
        let m = record(&file, &rs, 4).unwrap();
        assert_eq!(read(&file).unwrap(), rs);
        assert_eq!(m, Metrics::of(&rs, 4));
        assert_eq!(std::fs::read(&file).unwrap(), to_bytes(&rs).unwrap());
        assert_eq!(
            outcomes_beside("derived/table7/two_stage-s0.metrics.yaml"),
            "derived/table7/two_stage-s0.outcomes.parquet"
        );
    }
}
