//! Integrators, events, outcomes, the Lyapunov audit and the observer stream.
