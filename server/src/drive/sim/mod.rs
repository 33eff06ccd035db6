//! The simulated robot: steppers that behave like Phidget ones, and the platform hanging from their cables.

mod clock;
mod faults;
mod stepper;

pub use clock::SimClock;
pub use faults::Faults;
pub use stepper::SimStepper;

#[cfg(test)]
mod tests;
