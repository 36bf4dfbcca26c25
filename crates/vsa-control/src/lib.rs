//! # vsa-control (planned)
//!
//! The controllers of section V of the paper: joint stiffness control (eq. 13) and the two-layer controller
//! (eq. 14-16) with a slower Cartesian loop that keeps the desired stiffness for large deflections. See
//! issue 5; nothing is implemented yet.
