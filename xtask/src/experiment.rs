//! What every experiment of `cargo xtask reproduce` shares: the [`Experiment`] trait (compute, write data,
//! plot, write prose, report values), the [`Context`] it runs in, the reported [`Value`] and the
//! [`Outcome`] the report is assembled from.

use std::any::Any;
use std::path::{Path, PathBuf};

use anyhow::Result;
use serde::{Deserialize, Serialize};

/// Sample counts of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Every sample the report is made of.
    Full,
    /// Fewer samples, same code paths (`--quick`, what CI runs).
    Quick,
}

impl Mode {
    /// `quick` when the run is quick, `full` otherwise (the name the expected files use).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Full => "full",
            Mode::Quick => "quick",
        }
    }

    /// Picks `full` or `quick` by mode.
    pub fn pick<T>(self, full: T, quick: T) -> T {
        match self {
            Mode::Full => full,
            Mode::Quick => quick,
        }
    }
}

/// One reported number.
#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct Value {
    /// Name (unique within an experiment).
    pub name: String,
    /// The number.
    pub value: f64,
    /// Its unit (empty: none).
    pub unit: String,
}

/// A [`Value`] from its parts.
pub fn val(name: impl Into<String>, value: f64, unit: &str) -> Value {
    Value {
        name: name.into(),
        value,
        unit: unit.into(),
    }
}

/// What the experiments that ran earlier in the same reproduction published for later ones: typed values
/// (each producing experiment defines its type, for example `table1::Evidence`), at most one of each type.
#[derive(Default)]
pub struct Published {
    items: Vec<Box<dyn Any>>,
}

impl std::fmt::Debug for Published {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Published({} values)", self.items.len())
    }
}

impl Published {
    /// Nothing published.
    pub fn new() -> Self {
        Published::default()
    }

    /// Publishes `value` (replacing an earlier value of its type).
    pub fn put<T: Any>(&mut self, value: T) {
        self.items.retain(|b| !b.is::<T>());
        self.items.push(Box::new(value));
    }

    /// The published value of type `T`, if the experiment that produces it ran.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.items.iter().find_map(|b| b.downcast_ref::<T>())
    }

    /// Adds everything of `other`.
    pub fn extend(&mut self, other: Published) {
        for item in other.items {
            self.items
                .retain(|b| b.as_ref().type_id() != item.as_ref().type_id());
            self.items.push(item);
        }
    }
}

/// Where and how an experiment runs.
pub struct Context<'a> {
    /// The workspace root (fixtures are read below it).
    pub root: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// Sample counts.
    pub mode: Mode,
    /// What the experiments that ran before this one published.
    pub earlier: &'a Published,
}

/// What one experiment produced: its report section, its numbers and the files it wrote.
#[derive(Debug)]
pub struct Outcome {
    /// The report section (Markdown).
    pub prose: String,
    /// The reported numbers (written to `<name>.json`, compared by `--check`).
    pub values: Vec<Value>,
    /// The data and figure files written.
    pub files: Vec<PathBuf>,
    /// What it published for the experiments after it.
    pub published: Published,
}

/// One experiment of the reproduction, in four steps that pass data in memory: `compute` (all the numerical
/// work), `write_data` (CSV), `plot` (SVG and PNG), `prose` (the report section), plus the `values` that
/// `--check` compares.
pub trait Experiment {
    /// What `compute` produces and the other steps read.
    type Data;
    /// Runs the numerical work.
    fn compute(ctx: &Context<'_>) -> Result<Self::Data>;
    /// Writes the data files (CSV) into `out`; returns their paths.
    fn write_data(data: &Self::Data, out: &Path) -> Result<Vec<PathBuf>>;
    /// Draws the figures into `out`; returns their paths.
    fn plot(data: &Self::Data, out: &Path) -> Result<Vec<PathBuf>>;
    /// The report section.
    fn prose(data: &Self::Data) -> String;
    /// The reported numbers.
    fn values(data: &Self::Data) -> Vec<Value>;
    /// Typed values for the experiments that run after this one (default: none).
    fn publish(_data: &Self::Data, _to: &mut Published) {}
}

/// Runs the four steps of `E` in order.
pub fn run<E: Experiment>(ctx: &Context<'_>) -> Result<Outcome> {
    let data = E::compute(ctx)?;
    let mut files = E::write_data(&data, ctx.out)?;
    files.extend(E::plot(&data, ctx.out)?);
    let mut published = Published::new();
    E::publish(&data, &mut published);
    Ok(Outcome {
        prose: E::prose(&data),
        values: E::values(&data),
        files,
        published,
    })
}

/// A progress bar for a long step (hidden when stderr is not a terminal).
pub fn bar(len: u64, msg: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg:<28} [{bar:30}] {pos}/{len} {elapsed}")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(msg.to_string());
    pb
}

/// Median of the finite values (the upper middle for an even count); NaN if there is none.
pub fn upper_median(v: &[f64]) -> f64 {
    let mut v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_values_are_found_by_type_and_a_later_one_replaces_an_earlier() {
        let mut all = Published::new();
        assert!(all.get::<f64>().is_none());
        let mut one = Published::new();
        one.put(1.5f64);
        one.put("text");
        all.extend(one);
        let mut two = Published::new();
        two.put(2.5f64);
        all.extend(two);
        assert_eq!(all.get::<f64>(), Some(&2.5));
        assert_eq!(all.get::<&str>(), Some(&"text"));
        assert!(all.get::<u32>().is_none());
        assert_eq!(format!("{all:?}"), "Published(2 values)");
    }
}
