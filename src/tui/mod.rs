//! The live terminal UI of `navsim run`: playback of a run as braille plots.
