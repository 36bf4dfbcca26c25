//! # vsa-stiffness (planned)
//!
//! Stiffness algebra for robots with passively compliant, uncoupled joints (Albu-Schäffer et al., "Soft
//! Robotics: What Cartesian Stiffness Can We Obtain With Passively Compliant, Uncoupled Joints?", IROS 2004).
//!
//! This crate will own: validated Cartesian stiffness types with their blocks (eq. 8), the desired-stiffness
//! specification (eq. 9), bounded diagonal joint stiffness, the maps of eq. (1)-(5), the intuitive error
//! vector (eq. 11), the weighted Frobenius norm with the preset G of eq. (17), and the best joint stiffness at
//! a fixed posture (eq. 12 done right: exact where linear, compliance-space fit, bounded stiffness-space
//! optimum with multi-start). It sees Jacobians only, never a URDF. See issue 3; nothing is implemented yet.
