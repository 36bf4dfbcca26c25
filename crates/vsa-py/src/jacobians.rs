//! The batch of `Robot.jacobians`: many configurations' Jacobians written row-major into one array, on the
//! calling thread for small batches and in parallel blocks for large ones.

use vsa_kinematics::{Chain, JacobianFrame, KinematicsData};

/// Below this many configurations `jacobians` runs on the calling thread: a Jacobian takes about 0.1 us,
/// so a batch of 1000 is about as long as handing work to the pool and waking its threads.
pub(crate) const PARALLEL_MIN_BATCH: usize = 1024;

/// Configurations per parallel work item (one `KinematicsData` per worker, not per item).
pub(crate) const PARALLEL_BLOCK: usize = 256;

/// Writes the column-major 6 x n Jacobian row-major into `out` (length 6 n).
pub(crate) fn write_rows(j: &nalgebra::Matrix6xX<f64>, out: &mut [f64]) {
    let n = j.ncols();
    for (c, col) in j.as_slice().chunks_exact(6).enumerate() {
        for (r, x) in col.iter().enumerate() {
            out[r * n + c] = *x;
        }
    }
}

/// Whether two slices share memory (views of one buffer that numpy's borrow check does not see, such as two
/// memory maps of one file).
pub(crate) fn overlap(a: &[f64], b: &[f64]) -> bool {
    let (a, b) = (a.as_ptr_range(), b.as_ptr_range());
    a.start < b.end && b.start < a.end
}

/// The Jacobians of the configurations in `qs` (rows of n values) into `out` (6 n values per row).
pub(crate) fn fill_jacobians(
    chain: &Chain,
    data: &mut KinematicsData,
    qs: &[f64],
    out: &mut [f64],
    frame: JacobianFrame,
) -> Result<(), vsa_kinematics::KinematicsError> {
    let n = chain.dof();
    for (q, o) in qs.chunks_exact(n).zip(out.chunks_exact_mut(6 * n)) {
        let j = vsa_kinematics::compute_jacobian(chain, data, q, frame)?;
        write_rows(j, o);
    }
    Ok(())
}
