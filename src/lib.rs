//! rehab-fmu: the multi-mode adaptive controller of Liang et al. (2024) for a lower-limb
//! rehabilitation robot, and the 2-DOF leg it is validated against, exported as FMI 2.0
//! Co-Simulation FMUs.

pub mod fmi;
