//! Control allocation for vectored thrusters.
