//! Exit statuses, in one table (the README repeats it; `tests/cli.rs` triggers each one).
//! When several apply, the first in this order wins: 4, 130, 3, 1, 0.

/// Every scenario agrees.
pub const AGREE: u8 = 0;
/// Some scenario disagrees.
pub const DISAGREE: u8 = 1;
/// Bad input or usage: nothing was run and nothing was written.
pub const BAD_INPUT: u8 = 2;
/// A simulation blew up (NaN, runaway velocity, a block through the slider).
pub const SIMULATION_FAILED: u8 = 3;
/// The models ran but a report or recording could not be written (the table was printed; no
/// partial file was left).
pub const WRITE_FAILED: u8 = 4;
/// Stopped by Ctrl-C, SIGTERM or SIGHUP (128 + SIGINT, as shells report Ctrl-C): runs stop at
/// their next sample; reports and recordings are complete, a sweep's journal is kept for `--resume`.
pub const INTERRUPTED: u8 = 130;
