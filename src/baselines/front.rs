//! The advancing-front baseline (Feng, Han & Owen 2003): the packing the sampler starts
//! from ([`crate::optimize::front`]), alone.

use super::{BaselineError, RawRun};
pub use crate::optimize::front::FrontOptions;
use crate::optimize::front::{self, FrontError};
use crate::optimize::Psd;
use crate::polygon::Domain;

/// Runs the front; its discs are valid as placed (every acceptance is exact), so there
/// is nothing to fix.
pub(crate) fn run(
    domain: &Domain,
    psd: &Psd,
    o: &FrontOptions,
    seed: u64,
) -> Result<RawRun, BaselineError> {
    let run = front::run(domain, psd, o, seed).map_err(|e| match e {
        FrontError::Option(m) => BaselineError::Option(m),
        FrontError::NothingFits => BaselineError::NothingFits,
    })?;
    Ok(RawRun {
        unfixed: run.discs.clone(),
        fixed: run.discs,
        fix_rounds: 0,
        dropped: 0,
        work: run.candidates_tried,
        history: run.history,
    })
}
