//! Inverse kinematics of the planar arm (to come).
