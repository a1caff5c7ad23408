//! The program of a provenance record ([`ProgramInfo`]): its version, the
//! git commit it was built from, target, profile, compiler and the
//! blade-element kernel that runs; `wingbeat --version`; and whether two
//! records were written by the same program.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::UNKNOWN_COMMIT;
use crate::model::kernel::InstructionSet;
use crate::model::Kernel;

/// The program: version, what it was built from, the kernel it runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct ProgramInfo {
    /// `wingbeat`.
    pub name: String,
    /// The version in `Cargo.toml`.
    pub version: String,
    /// The git commit it was built from, or
    /// `unknown (not built from a git checkout)`.
    pub commit: String,
    /// `true` when tracked files differed from that commit at build time
    /// (the commit alone does not identify the program), `false`, or
    /// `null` when unknown.
    pub dirty: Option<bool>,
    /// Target triple (`x86_64-unknown-linux-gnu`).
    pub target: String,
    /// Cargo profile (`release`, `debug`).
    pub profile: String,
    /// `rustc --version` of the compiler.
    pub rustc: String,
    /// The blade-element kernel that runs.
    pub kernel: KernelInfo,
}

/// The blade-element kernel: which one, and which build of its vectorised
/// loops this machine runs (both builds give the same bits,
/// `model/kernel.rs`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct KernelInfo {
    /// `fast` (the default of every model) or `reference`.
    pub blade_element: String,
    /// `avx2+fma` or `portable`.
    pub instruction_set: String,
}

impl ProgramInfo {
    /// This program, as built (`build.rs`) and on this machine.
    pub fn current() -> ProgramInfo {
        ProgramInfo {
            name: env!("CARGO_PKG_NAME").into(),
            version: env!("CARGO_PKG_VERSION").into(),
            commit: match env!("WINGBEAT_GIT_COMMIT") {
                "" => UNKNOWN_COMMIT.into(),
                commit => commit.into(),
            },
            dirty: match env!("WINGBEAT_GIT_DIRTY") {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            },
            target: env!("WINGBEAT_BUILD_TARGET").into(),
            profile: env!("WINGBEAT_BUILD_PROFILE").into(),
            rustc: env!("WINGBEAT_RUSTC").into(),
            kernel: KernelInfo {
                // What `WingModel::new` builds every model of a study with.
                blade_element: Kernel::default().name().into(),
                instruction_set: InstructionSet::detected().name().into(),
            },
        }
    }

    /// The commit, with ` (modified)` for a dirty tree.
    pub fn commit_text(&self) -> String {
        match self.dirty {
            Some(true) => format!("{} (modified)", self.commit),
            _ => self.commit.clone(),
        }
    }

    /// `wingbeat --version`: the version, then commit, target and profile,
    /// the kernel.
    pub fn long_version(&self) -> String {
        format!(
            "{}\ncommit {}\ntarget {} ({})\nkernel {} blade elements, {}\n{}",
            self.version,
            self.commit_text(),
            self.target,
            self.profile,
            self.kernel.blade_element,
            self.kernel.instruction_set,
            self.rustc
        )
    }

    /// Why `other` may not be the same program (version, commit, a dirty
    /// or unknown build), or `None` when it is. The kernel's instruction
    /// set does not count: both builds give the same bits.
    pub fn differs_from(&self, other: &ProgramInfo) -> Option<String> {
        if self.version != other.version {
            return Some(format!("version {} ≠ {}", other.version, self.version));
        }
        if self.commit != other.commit {
            return Some(format!("commit {} ≠ {}", other.commit, self.commit));
        }
        if self.commit == UNKNOWN_COMMIT {
            return Some("the commit of neither build is known".into());
        }
        if self.dirty != Some(false) || other.dirty != Some(false) {
            return Some(format!(
                "built from a modified tree at commit {}: the commit does not identify the program",
                self.commit
            ));
        }
        if self.target != other.target || self.profile != other.profile {
            return Some(format!(
                "target {} ({}) ≠ {} ({})",
                other.target, other.profile, self.target, self.profile
            ));
        }
        None
    }
}
