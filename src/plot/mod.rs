//! `navsim plot`: publication-style SVG figures.
