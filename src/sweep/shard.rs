//! Shards of a sweep for job arrays: which points one job runs, and the merge of the
//! shards' rows back into the table a single run gives.

use crate::error::{Error, Result};

/// Shard `index` of `count` (0-based): the points `i` with `i % count == index`.
///
/// Interleaving the points (rather than cutting the list into blocks) spreads the
/// expensive corners of a grid over every shard. Shard `K/N` of a list of `total` points
/// runs [`Shard::indices`]; [`merge_shards`] puts the `N` shards' rows back in point
/// order, equal to the unsharded sweep's.
///
/// # Examples
///
/// ```
/// use geardyn::sweep::{Shard, merge_shards};
///
/// # fn main() -> geardyn::Result<()> {
/// let shard: Shard = "1/3".parse()?;
/// assert_eq!(shard.indices(8).collect::<Vec<_>>(), vec![1, 4, 7]);
/// // Three jobs, each squaring its points, merged:
/// let rows = (0..3).flat_map(|k| Shard::new(k, 3).unwrap().indices(8).map(|i| (i, i * i)));
/// assert_eq!(merge_shards(rows, 8)?, (0..8).map(|i| i * i).collect::<Vec<_>>());
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Default for Shard {
    /// The whole sweep: shard `0/1`.
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `count` if it is 0, or `index` if it is not below
    /// `count`.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 {
            return Err(Error::invalid(
                "count",
                count,
                "expected at least one shard",
            ));
        }
        if index >= count {
            return Err(Error::invalid(
                "index",
                index,
                format!(
                    "expected a shard index below the shard count {count} (indices start at 0)"
                ),
            ));
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm job array, from the environment: `SLURM_ARRAY_TASK_ID` minus
    /// `SLURM_ARRAY_TASK_MIN` (0 when unset) of `SLURM_ARRAY_TASK_COUNT`; `None` when
    /// `SLURM_ARRAY_TASK_ID` or `SLURM_ARRAY_TASK_COUNT` is not set. `sbatch --array=0-7`
    /// and `--array=1-8` both give the shards `0/8` to `7/8`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the variable whose value is not a number, or as
    /// [`Shard::new`].
    pub fn from_slurm_env() -> Result<Option<Self>> {
        Self::from_vars(|name| std::env::var(name).ok())
    }

    /// [`Shard::from_slurm_env`] with the variables looked up by `var` (for tests and for
    /// other schedulers' names mapped onto Slurm's).
    ///
    /// # Errors
    /// As [`Shard::from_slurm_env`].
    pub fn from_vars(var: impl Fn(&str) -> Option<String>) -> Result<Option<Self>> {
        let number = |name: &'static str| -> Result<Option<usize>> {
            var(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| {
                        Error::invalid(name, v.clone(), "expected a non-negative integer")
                    })
                })
                .transpose()
        };
        let (Some(id), Some(count)) = (
            number("SLURM_ARRAY_TASK_ID")?,
            number("SLURM_ARRAY_TASK_COUNT")?,
        ) else {
            return Ok(None);
        };
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let index = id.checked_sub(min).ok_or_else(|| {
            Error::invalid(
                "SLURM_ARRAY_TASK_ID",
                id,
                format!("expected at least SLURM_ARRAY_TASK_MIN = {min}"),
            )
        })?;
        Self::new(index, count).map(Some)
    }

    /// The shard's index (0-based).
    pub fn index(&self) -> usize {
        self.index
    }

    /// The number of shards.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether this is the whole sweep (`0/1`).
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// The indices of this shard's points among `total`, in increasing order.
    pub fn indices(&self, total: usize) -> impl Iterator<Item = usize> + use<> {
        (self.index..total).step_by(self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = Error;

    /// `"K/N"`: shard `K` (0-based) of `N`.
    fn from_str(s: &str) -> Result<Self> {
        let parse = |part: &str| part.trim().parse::<usize>().ok();
        match s.split_once('/').map(|(k, n)| (parse(k), parse(n))) {
            Some((Some(k), Some(n))) => Shard::new(k, n),
            _ => Err(Error::invalid(
                "shard",
                s.to_string(),
                "expected K/N with integers 0 <= K < N, such as 0/4",
            )),
        }
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Joins rows tagged with their point index (from any number of shards, in any order)
/// into one list in point order, checking that every point of `0..total` is there
/// exactly once.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `point` (with its index) for a point out of range,
/// present twice, or missing.
pub fn merge_shards<R>(rows: impl IntoIterator<Item = (usize, R)>, total: usize) -> Result<Vec<R>> {
    let mut slots: Vec<Option<R>> = std::iter::repeat_with(|| None).take(total).collect();
    for (i, row) in rows {
        let Some(slot) = slots.get_mut(i) else {
            return Err(Error::invalid(
                "point",
                i,
                format!("expected a point index below the sweep's {total} points"),
            ));
        };
        if slot.replace(row).is_some() {
            return Err(Error::invalid(
                "point",
                i,
                "appears in more than one row (a shard merged twice?)",
            ));
        }
    }
    slots
        .into_iter()
        .enumerate()
        .map(|(i, row)| {
            row.ok_or_else(|| Error::invalid("point", i, "is missing (a shard not merged?)"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_points() {
        for count in 1..6 {
            let mut all: Vec<usize> = (0..count)
                .flat_map(|k| Shard::new(k, count).unwrap().indices(17))
                .collect();
            all.sort_unstable();
            assert_eq!(all, (0..17).collect::<Vec<_>>());
        }
    }

    #[test]
    fn parse_and_display_round_trip() {
        let s: Shard = " 2 / 5 ".parse().unwrap();
        assert_eq!((s.index(), s.count()), (2, 5));
        assert_eq!(s.to_string(), "2/5");
        for bad in ["5/5", "1/0", "x/2", "3", "-1/2", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn slurm_variables() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_vars(env(&[])).unwrap(), None);
        const ONE_BASED: &[(&str, &str)] = &[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(
            Shard::from_vars(env(ONE_BASED)).unwrap(),
            Some(Shard::new(2, 4).unwrap())
        );
        const BAD: &[(&str, &str)] = &[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        let e = Shard::from_vars(env(BAD)).unwrap_err().to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_ID"), "{e}");
        const PAST: &[(&str, &str)] = &[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert!(Shard::from_vars(env(PAST)).is_err());
    }

    #[test]
    fn merge_refuses_duplicates_gaps_and_strays() {
        assert!(merge_shards([(0, 'a'), (0, 'b')], 1).is_err());
        assert!(merge_shards([(0, 'a')], 2).is_err());
        assert!(merge_shards([(2, 'a')], 2).is_err());
        assert_eq!(
            merge_shards([(1, 'b'), (0, 'a')], 2).unwrap(),
            vec!['a', 'b']
        );
    }
}
