//! Arguments shared by the commands: the chain, joint vectors, and the checks of values that are probably a
//! mistake.

use std::path::{Path, PathBuf};

use vsa_io::LimitPolicy;
use vsa_kinematics::Chain;

use crate::error::{CliError, CliResult};

/// `--urdf F [--base B] --tip T`.
#[derive(clap::Args, Debug, Clone)]
pub struct ChainArgs {
    /// URDF file of the robot.
    #[arg(long)]
    pub urdf: PathBuf,
    /// Base link (default: the URDF's root link).
    #[arg(long)]
    pub base: Option<String>,
    /// Tip link; the chain is the path from the base to it (`vsa info --urdf F` lists the candidates).
    #[arg(long)]
    pub tip: String,
}

impl ChainArgs {
    /// Loads the chain.
    pub fn load(&self) -> CliResult<Chain> {
        load_urdf(&self.urdf, self.base.as_deref(), &self.tip)
    }
}

/// Loads the chain; every error names the URDF file (the parser's messages already do, the chain errors
/// such as an unknown link get it prefixed).
pub fn load_urdf(path: &Path, base: Option<&str>, tip: &str) -> CliResult<Chain> {
    Chain::from_urdf_file(path, base, tip).map_err(|e| {
        let msg = e.to_string();
        let file = path.display().to_string();
        if msg.contains(&file) {
            CliError::Input(msg)
        } else {
            CliError::Input(format!("{file}: {msg}"))
        }
    })
}

/// A comma-separated list of finite numbers given as `--{what}`.
pub fn parse_list(what: &str, s: &str) -> CliResult<Vec<f64>> {
    s.split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, t)| {
            let v: f64 = t.parse().map_err(|_| {
                CliError::Input(format!("--{what}: entry {i} '{t}' is not a number"))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CliError::Input(format!(
                    "--{what}: entry {i} is {t}, not a finite number"
                )))
            }
        })
        .collect()
}

/// `--allow-outside-limits`, for the commands that take joint values.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct LimitArgs {
    /// Accept joint values outside the URDF's limits (with a warning on stderr) instead of refusing them; a
    /// search's start (--q0) is then clamped into them.
    #[arg(long)]
    pub allow_outside_limits: bool,
}

impl LimitArgs {
    fn policy(self) -> LimitPolicy {
        if self.allow_outside_limits {
            LimitPolicy::Allow
        } else {
            LimitPolicy::Refuse
        }
    }
}

/// The joint vector of `--{flag}`: parsed, one value per joint, plausible (see
/// [`vsa_io::check_joint_values`]) and inside the limits unless `--allow-outside-limits`; warnings go to
/// stderr.
pub fn joint_values(chain: &Chain, s: &str, flag: &str, limits: LimitArgs) -> CliResult<Vec<f64>> {
    let q = parse_list(flag, s)?;
    let warnings = vsa_io::check_joint_values(chain, &q, &format!("--{flag}"), limits.policy())?;
    for w in warnings {
        eprintln!("vsa: warning: {w}");
    }
    Ok(q)
}

/// [`joint_values`] for the start posture of a search (`--q0`): outside the limits (with
/// `--allow-outside-limits`) it is clamped into them, with a warning, since the searches run inside them.
pub fn start_values(chain: &Chain, s: &str, limits: LimitArgs) -> CliResult<Vec<f64>> {
    let mut q = joint_values(chain, s, "q0", limits)?;
    if let Some(w) = vsa_io::clamp_start(chain, &mut q, "--q0") {
        eprintln!("vsa: warning: {w}");
    }
    Ok(q)
}
