//! Bridges between the general engine and the grid system.
