//! stiffness
