//! cablebot's geometry layer: pure functions from coil positions and cable lengths to points, and back.
