//! The physics layers on their own: involute geometry, mesh stiffness models, contact laws,
//! tooth friction and load sharing.

mod contact;
mod friction;
mod geometry;
mod iso6336;
mod stiffness;
mod tooth;
