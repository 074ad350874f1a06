//! The population of legs that are not the controller's model (tests/closed_loop/any_leg.rs,
//! tests/closed_loop/slow_loops.rs): each property at its extreme alone, then seeded
//! combinations of all.

use rehab_fmu::dynamics::Robot;
use rehab_fmu::plant::joints::Joints;
use rehab_fmu::plant::leg::Leg;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::plant::sensor::{Sensor, SensorParams, SplitMix64};

#[derive(Debug, Clone, Copy)]
pub struct LegSpec {
    pub name: &'static str,
    pub robot: Robot,
    pub joints: Joints,
    pub sensor: SensorParams,
}

pub fn nominal(name: &'static str) -> LegSpec {
    LegSpec {
        name,
        robot: Robot::default(),
        joints: Joints::default(),
        sensor: SensorParams::default(),
    }
}

/// The seeded part of the population draws from the sensors' generator.
struct Rng(SplitMix64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.uniform()
    }
}

/// The population: each property at its extreme alone, then seeded combinations of all.
pub fn population() -> Vec<LegSpec> {
    let r0 = Robot::default();
    let mut v = Vec::new();
    let mut add = |name, f: &dyn Fn(&mut LegSpec)| {
        let mut s = nominal(name);
        f(&mut s);
        v.push(s);
    };
    add("masses +20 %", &|s| {
        s.robot.m1 = 1.2 * r0.m1;
        s.robot.m2 = 1.2 * r0.m2;
    });
    add("masses -20 %", &|s| {
        s.robot.m1 = 0.8 * r0.m1;
        s.robot.m2 = 0.8 * r0.m2;
    });
    add("thigh +20 %, calf -20 %", &|s| {
        s.robot.m1 = 1.2 * r0.m1;
        s.robot.m2 = 0.8 * r0.m2;
    });
    add("centres of mass +15 %", &|s| {
        s.robot.lc1 = 1.15 * r0.lc1;
        s.robot.lc2 = 1.15 * r0.lc2;
    });
    add("centres of mass -15 %", &|s| {
        s.robot.lc1 = 0.85 * r0.lc1;
        s.robot.lc2 = 0.85 * r0.lc2;
    });
    add("lengths +5 %", &|s| {
        s.robot.l1 = 1.05 * r0.l1;
        s.robot.l2 = 1.05 * r0.l2;
    });
    add("lengths -5 %", &|s| {
        s.robot.l1 = 0.95 * r0.l1;
        s.robot.l2 = 0.95 * r0.l2;
    });
    add("inertia 0.1 kg m2", &|s| {
        s.robot.i1c = 0.1;
        s.robot.i2c = 0.1;
    });
    add("damping 0.5", &|s| s.joints.b = [0.5, 0.5]);
    add("Coulomb 0.5", &|s| s.joints.fc = [0.5, 0.5]);
    add("stiffness 5", &|s| s.joints.k = [5.0, 5.0]);
    add("noise", &|s| {
        s.sensor.noise_q = 1e-4;
        s.sensor.noise_dq = 2e-3;
        s.sensor.seed = 7;
    });
    add("delay 3 ms", &|s| s.sensor.delay = 3);
    add("heavy, friction, noise, delay", &|s| {
        s.robot.m1 = 1.2 * r0.m1;
        s.robot.m2 = 1.2 * r0.m2;
        s.joints.b = [0.5, 0.5];
        s.joints.fc = [0.5, 0.5];
        s.sensor.noise_q = 1e-4;
        s.sensor.noise_dq = 2e-3;
        s.sensor.delay = 3;
    });
    let mut rng = Rng(SplitMix64(2024));
    let names = [
        "seeded 1", "seeded 2", "seeded 3", "seeded 4", "seeded 5", "seeded 6", "seeded 7",
        "seeded 8",
    ];
    for name in names {
        let mut s = nominal(name);
        let r = &mut s.robot;
        r.m1 = r0.m1 * rng.uniform(0.8, 1.2);
        r.m2 = r0.m2 * rng.uniform(0.8, 1.2);
        r.lc1 = r0.lc1 * rng.uniform(0.85, 1.15);
        r.lc2 = r0.lc2 * rng.uniform(0.85, 1.15);
        r.l1 = r0.l1 * rng.uniform(0.95, 1.05);
        r.l2 = r0.l2 * rng.uniform(0.95, 1.05);
        r.i1c = rng.uniform(0.0, 0.1);
        r.i2c = rng.uniform(0.0, 0.1);
        s.joints.b = [rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.5)];
        s.joints.fc = [rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.5)];
        s.joints.k = [rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0)];
        s.sensor.noise_q = 1e-4;
        s.sensor.noise_dq = 2e-3;
        s.sensor.seed = rng.uniform(1.0, 1e6) as u64;
        s.sensor.delay = rng.uniform(0.0, 3.99) as usize;
        v.push(s);
    }
    v
}

pub fn leg(spec: &LegSpec, scenario: &str) -> Leg {
    let mut leg = Leg::new(spec.robot, Scenario::built_in(scenario).unwrap(), 0.0);
    leg.joints = spec.joints;
    leg.sensor = Sensor::new(spec.sensor);
    leg.restart_sensor();
    leg
}
