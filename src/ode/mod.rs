//! The ODE layer.
