//! `navsim gen`: random valid scenarios (Assumption 1 respected).
