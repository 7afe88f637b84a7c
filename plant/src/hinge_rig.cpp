// SPDX-License-Identifier: MIT
// Bullet model of the one-axis rig: a rigid frame on a btHingeConstraint with
// stops, viscous and dry hinge friction, rotor thrust applied at the arm tips
// along the body Z axis through first-order rotor lag, and the IMU's specific
// force and rate computed at its mounting point (tangential and centripetal
// terms included).
#include "hil/hinge_rig.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>

namespace hil {

namespace {
constexpr double kGravity = 9.80665;
// Rotor positions in the body frame: 1 and 3 on the +Y/-Y arm (they turn the
// frame about X: theta'' ~ v1 - v3), 2 and 4 on the -X/+X arm.
const btVector3 kRotorDir[kRigMotors] = {{0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}};

// One body on one hinge, nothing to collide with: the collision pools stay tiny (the
// defaults, 4096 manifolds and algorithms, cost a few MB of memset at every start).
btDefaultCollisionConstructionInfo small_pools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 8;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 8;
    return info;
}

}  // namespace

struct HingeRig::World {
    btDefaultCollisionConfiguration config{small_pools()};
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
    btBoxShape shape{btVector3(0.225, 0.225, 0.04)};
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<btHingeConstraint> hinge;
};

HingeRig::HingeRig(const RigParams &p, double initial_angle_rad) : p_(p), w_(std::make_unique<World>()) {
    w_->world.setGravity(btVector3(0, 0, -kGravity));
    // Hinge axis = world X through the origin; the body's centre of mass sits com_offset_z above it.
    btTransform start;
    start.setIdentity();
    start.setRotation(btQuaternion(btVector3(1, 0, 0), initial_angle_rad));
    start.setOrigin(start.getBasis() * btVector3(0, 0, p.com_offset_z_m));
    w_->motion = std::make_unique<btDefaultMotionState>(start);
    const btVector3 inertia(p.inertia_kg_m2, p.inertia_kg_m2, 2.0 * p.inertia_kg_m2);
    btRigidBody::btRigidBodyConstructionInfo info(p.mass_kg, w_->motion.get(), &w_->shape, inertia);
    w_->body = std::make_unique<btRigidBody>(info);
    body_ = w_->body.get();
    body_->setActivationState(DISABLE_DEACTIVATION);
    body_->setDamping(0, 0);
    w_->world.addRigidBody(body_);
    const btVector3 pivot_in_body(0, 0, -p.com_offset_z_m);
    w_->hinge = std::make_unique<btHingeConstraint>(*body_, pivot_in_body, btVector3(1, 0, 0));
    w_->hinge->setLimit(static_cast<btScalar>(-p.angle_limit_rad - initial_angle_rad),
                        static_cast<btScalar>(p.angle_limit_rad - initial_angle_rad));
    w_->world.addConstraint(w_->hinge.get());
    observe(p.step_s);
    state_.t_s = 0;
}

HingeRig::~HingeRig() {
    w_->world.removeConstraint(w_->hinge.get());
    w_->world.removeRigidBody(body_);
}

double esc_command(const RigParams &p, double high_s, double period_s) {
    const bool signal = period_s > 0 && period_s <= 1.0 / p.esc_min_rate_hz && high_s > 0;
    const double c = signal ? (high_s - p.esc_min_pulse_s) / (p.esc_max_pulse_s - p.esc_min_pulse_s) : 0.0;
    return c < 0 ? 0 : (c > 1 ? 1 : c);
}

void HingeRig::set_esc_input(unsigned motor, double high_s, double period_s) {
    const bool signal = period_s > 0 && period_s <= 1.0 / p_.esc_min_rate_hz && high_s > 0;
    state_.pulse_s[motor] = signal ? high_s : 0.0;
    command_[motor] = esc_command(p_, high_s, period_s);
}

void HingeRig::step() {
    const double dt = p_.step_s;
    // First-order rotor lag, discretised exactly for a held command.
    const double k = 1.0 - std::exp(-dt / p_.motor_time_constant_s);
    const btTransform &tr = body_->getCenterOfMassTransform();
    const btMatrix3x3 &R = tr.getBasis();
    for (unsigned i = 0; i < 4; ++i) {
        state_.thrust_N[i] += (p_.thrust_full_N * command_[i] - state_.thrust_N[i]) * k;
        const btVector3 arm_body = kRotorDir[i] * p_.arm_length_m - btVector3(0, 0, p_.com_offset_z_m);
        const btVector3 force = R * btVector3(0, 0, state_.thrust_N[i]);
        body_->applyForce(force, R * arm_body);
    }
    const double omega = body_->getAngularVelocity().x();
    double friction = -p_.hinge_viscous_N_m_s * omega;
    if (p_.hinge_coulomb_N_m > 0 && omega != 0) friction -= std::copysign(p_.hinge_coulomb_N_m, omega);
    body_->applyTorque(btVector3(friction + disturbance_, 0, 0));
    w_->world.stepSimulation(dt, 1, dt);
    state_.t_s += dt;
    state_.disturbance_N_m = disturbance_;
    observe(dt);
}

void HingeRig::observe(double dt) {
    const btTransform &tr = body_->getCenterOfMassTransform();
    const btMatrix3x3 &R = tr.getBasis();
    state_.angle_rad = std::atan2(R[2][1], R[1][1]);
    const btVector3 w = body_->getAngularVelocity();
    const btVector3 v = body_->getLinearVelocity();
    state_.rate_rad_s = w.x();
    const btVector3 alpha = (w - btVector3(prev_omega_[0], prev_omega_[1], prev_omega_[2])) / dt;
    const btVector3 a_com = (v - btVector3(prev_vel_[0], prev_vel_[1], prev_vel_[2])) / dt;
    for (int i = 0; i < 3; ++i) { prev_omega_[i] = w[i]; prev_vel_[i] = v[i]; }
    const btVector3 r = R * (btVector3(p_.imu_offset_x_m, p_.imu_offset_y_m, p_.imu_offset_z_m) -
                             btVector3(0, 0, p_.com_offset_z_m));
    const btVector3 a_imu = a_com + alpha.cross(r) + w.cross(w.cross(r));
    const btVector3 f_body = R.transpose() * (a_imu + btVector3(0, 0, kGravity));
    const btVector3 w_body = R.transpose() * w;
    const btVector3 b_body = R.transpose() * btVector3(p_.field_gauss[0], p_.field_gauss[1], p_.field_gauss[2]);
    for (int i = 0; i < 3; ++i) {
        state_.imu.rate_rad_s[i] = w_body[i];
        state_.imu.specific_force_m_s2[i] = f_body[i];
        state_.imu.field_gauss[i] = b_body[i];
    }
}

}  // namespace hil
