/* The MuJoCo helpers the physics checks share: the simulated hand (HandDriver: PD servos, the torque-limited close
   and the BarrettHand's TorqueSwitch breakaway), model ids and body poses. Used by validateGraspPhysics() and
   replayPickAndPlace(). */
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "PhysicsInternal.h"

namespace ompl_grasp
{
    namespace physics_detail
    {
        namespace
        {
            constexpr double kStallSpeed = 0.2;     // rad/s: a saturated proximal slower than this has stalled
            constexpr double kRatchetSlack = 0.005;  // rad a worm-driven finger joint may give back (0.6 mm at 0.12 m)
        }

        int requireId(const mjModel *m, int type, const std::string &name)
        {
            const int id = mj_name2id(m, type, name.c_str());
            if (id < 0)
                throw std::logic_error("physics: generated model lacks '" + name + "'");
            return id;
        }

        Eigen::Isometry3d bodyPose(const mjData *d, int body)
        {
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    X.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
            X.translation() << d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2];
            return X;
        }

        std::string stepTrouble(const mjData *d)
        {
            if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQVEL].number > 0 ||
                d->warning[mjWARN_BADQPOS].number > 0)
                return "simulation became unstable";
            if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0)
                return "simulation ran out of contact / constraint capacity";
            return "";
        }

        void liftOutOfPenetration(const mjModel *m, mjData *d, int body, int freeJoint,
                                  const std::function<bool(int)> &isSupport)
        {
            for (int iter = 0; iter < 3; ++iter)
            {
                double pen = 0.0;
                for (int c = 0; c < d->ncon; ++c)
                {
                    const mjContact &con = d->contact[c];
                    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
                    if ((b1 == body && isSupport(b2)) || (b2 == body && isSupport(b1)))
                        pen = std::max(pen, -con.dist);
                }
                if (pen < 1e-4)
                    break;
                d->qpos[m->jnt_qposadr[freeJoint] + 2] += pen;
                mj_forward(m, d);
            }
        }

        ModelIndex indexModel(const RobotModel &model, const mjModel *m, const std::vector<SceneObject> &objects,
                              std::size_t targetIndex)
        {
            ModelIndex x;
            for (int i = 0; i < model.armDof(); ++i)
            {
                const int jid = requireId(m, mjOBJ_JOINT, jointName(model.joints()[model.armJoints()[i]]));
                x.armQ.push_back(m->jnt_qposadr[jid]);
                x.armV.push_back(m->jnt_dofadr[jid]);
            }
            x.bodyLink.assign(static_cast<std::size_t>(m->nbody), -1);
            x.handBody.assign(static_cast<std::size_t>(m->nbody), 0);
            for (std::size_t l = 0; l < model.links().size(); ++l)
            {
                const int b = requireId(m, mjOBJ_BODY, linkName(model.links()[l]));
                x.bodyLink[static_cast<std::size_t>(b)] = static_cast<int>(l);
                x.handBody[static_cast<std::size_t>(b)] = model.links()[l].isHand ? 1 : 0;
            }
            for (std::size_t i = 0; i < objects.size(); ++i)
                if (i != targetIndex)
                {
                    const SceneObject &o = objects[i];
                    for (std::size_t p = 0; p < o.primitives.size(); ++p)
                        x.owner[requireId(m, mjOBJ_GEOM, staticGeomName(i, o, p))] = o.id;
                    for (std::size_t k = 0; k < o.meshes.size(); ++k)
                        x.owner[requireId(m, mjOBJ_GEOM, staticMeshGeomName(i, o, k))] = o.id;
                    for (std::size_t k = 0; k < o.planes.size(); ++k)
                        x.owner[requireId(m, mjOBJ_GEOM, staticPlaneGeomName(i, o, k))] = o.id;
                }
            return x;
        }

        HandDriver::HandDriver(const RobotModel &model, const mjModel *m, const PhysicsOptions &options)
          : model_(model), options_(options), layout_(handLayout(model)), nh_(model.handDof())
        {
            handQ_.resize(nh_);
            handV_.resize(nh_);
            handAct_.resize(nh_);
            handJnt_.resize(nh_);
            for (int k = 0; k < nh_; ++k)
            {
                const RobotJoint &j = model.joints()[model.handJoints()[k]];
                const int jid = requireId(m, mjOBJ_JOINT, jointName(j));
                handJnt_[k] = jid;
                handQ_[k] = m->jnt_qposadr[jid];
                handV_[k] = m->jnt_dofadr[jid];
                handAct_[k] = requireId(m, mjOBJ_ACTUATOR, "act:" + j.name);
            }
            savedRange_.resize(2 * nh_);
            savedForceRange_.resize(2 * nh_);
            for (int k = 0; k < nh_; ++k)
            {
                savedRange_[2 * k] = m->jnt_range[2 * handJnt_[k]];
                savedRange_[2 * k + 1] = m->jnt_range[2 * handJnt_[k] + 1];
                savedForceRange_[2 * k] = m->actuator_forcerange[2 * handAct_[k]];
                savedForceRange_[2 * k + 1] = m->actuator_forcerange[2 * handAct_[k] + 1];
            }
            ratchet_ = options.nonBackdrivableFingers && model.hand().family == HandFamily::Barrett;
            preshape_ = closedHand_ = Eigen::VectorXd::Zero(nh_);
            closeDir_.assign(nh_, 1.0);
            closeLimit_.assign(nh_, 0.0);
        }

        void HandDriver::prepareClose(const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand)
        {
            preshape_ = preshape;
            closedHand_ = closedHand;
            for (int k = 0; k < nh_; ++k)
            {
                const RobotJoint &j = model_.joints()[model_.handJoints()[k]];
                closeDir_[k] = closedHand[k] >= preshape[k] ? 1.0 : -1.0;
                const bool limited = j.type == JointType::Revolute || j.type == JointType::Prismatic;
                closeLimit_[k] = limited ? (closeDir_[k] > 0 ? j.upper : j.lower) : preshape[k] + closeDir_[k] * M_PI;
            }
            brokenAway_.assign(nh_, 0);
            distalStart_.assign(nh_, 0.0);
            distalStartTime_.assign(nh_, 0.0);
            lockRef_.assign(nh_, 0.0);
            distalRef_.assign(nh_, 0.0);
            for (int h = 0; h < nh_; ++h)
                distalRef_[h] = preshape[h];
            syncTime_ = 0.0;
            if (options_.synchronisedClose)
                for (int k = 0; k < nh_; ++k)
                    if (layout_.role[k] == HandRole::Proximal)
                    {
                        const RobotJoint &j = model_.joints()[model_.handJoints()[k]];
                        syncTime_ = std::max(syncTime_, std::abs(closedHand[k] - preshape[k]) /
                                                            fingerSpeed(model_, j, options_.closeSpeed));
                    }
        }

        double HandDriver::travelTime() const
        {
            double travel = 0.0;
            for (int k = 0; k < nh_; ++k)
                if (layout_.role[k] == HandRole::Proximal)
                {
                    const RobotJoint &j = model_.joints()[model_.handJoints()[k]];
                    double t = std::abs(closeLimit_[k] - preshape_[k]);
                    const int dk = layout_.distalOf[k];
                    if (dk >= 0)
                        t += std::abs(closeLimit_[dk] - preshape_[dk]);
                    travel = std::max(travel, t / fingerSpeed(model_, j, options_.closeSpeed));  // s
                }
            return travel + syncTime_;
        }

        void HandDriver::limitOpening(mjModel *m)
        {
            for (int k = 0; k < nh_; ++k)
            {
                const int jid = handJnt_[k];
                if (layout_.role[k] != HandRole::Held && m->jnt_limited[jid])
                {
                    mjtNum *range = m->jnt_range + 2 * jid;
                    if (closedHand_[k] >= preshape_[k])
                        range[0] = std::max<mjtNum>(range[0], preshape_[k]);
                    else
                        range[1] = std::min<mjtNum>(range[1], preshape_[k]);
                }
            }
        }

        void HandDriver::restoreRanges(mjModel *m) const
        {
            for (int k = 0; k < nh_; ++k)
            {
                m->jnt_range[2 * handJnt_[k]] = savedRange_[2 * k];
                m->jnt_range[2 * handJnt_[k] + 1] = savedRange_[2 * k + 1];
                m->actuator_forcerange[2 * handAct_[k]] = savedForceRange_[2 * k];
                m->actuator_forcerange[2 * handAct_[k] + 1] = savedForceRange_[2 * k + 1];
            }
        }

        void HandDriver::servo(mjData *d, int h, double ref, double vref) const
        {
            const RobotJoint &j = model_.joints()[model_.handJoints()[h]];
            d->ctrl[handAct_[h]] = ref + handKv(j) / handKp(j) * vref;
        }

        void HandDriver::hold(mjData *d, const Eigen::VectorXd &ref) const
        {
            for (int h = 0; h < nh_; ++h)
                servo(d, h, ref[h], 0.0);
        }

        Eigen::VectorXd HandDriver::position(const mjData *d) const
        {
            Eigen::VectorXd q(nh_);
            for (int h = 0; h < nh_; ++h)
                q[h] = d->qpos[handQ_[h]];
            return q;
        }

        void HandDriver::close(mjModel *m, mjData *d, double t, double tc)
        {
            if (tc >= 0.0 && ratchet_)
                for (int h = 0; h < nh_; ++h)
                {
                    // worm drive: the object cannot push the joint back open past where it has closed to (the limit on
                    // the opening side follows it; restoreRanges() undoes this too)
                    const int jid = handJnt_[h];
                    if (layout_.role[h] == HandRole::Held || !m->jnt_limited[jid] ||
                        m->jnt_type[jid] != mjJNT_HINGE)
                        continue;
                    const double q = d->qpos[handQ_[h]];
                    mjtNum *range = m->jnt_range + 2 * jid;
                    if (closeDir_[h] > 0.0)
                        range[0] = std::max<mjtNum>(range[0], std::min<mjtNum>(q - kRatchetSlack, range[1]));
                    else
                        range[1] = std::min<mjtNum>(range[1], std::max<mjtNum>(q + kRatchetSlack, range[0]));
                }
            for (int h = 0; h < nh_; ++h)
            {
                if (layout_.role[h] == HandRole::Held || tc < 0.0)
                {
                    servo(d, h, preshape_[h], 0.0);
                    continue;
                }
                if (layout_.role[h] != HandRole::Proximal)
                    continue;
                // proximal: ramp toward the closing limit at closeSpeed; after breakaway either locked where it
                // stalled or still pushing (options.lockProximalOnBreakaway)
                const double lim = closeLimit_[h];
                const double q = d->qpos[handQ_[h]], qd = d->qvel[handV_[h]];
                const int dh = layout_.distalOf[h];
                const RobotJoint &pj = model_.joints()[model_.handJoints()[h]];
                const bool prismatic = pj.type == JointType::Prismatic;
                const double speed = fingerSpeed(model_, pj, options_.closeSpeed);
                const bool saturated =
                    std::abs(d->actuator_force[handAct_[h]]) >= 0.95 * fingerLimit(model_, pj, options_.fingerTorque);
                // stall: slower than kStallSpeed rad/s (prismatic: 2.5 % of the closing speed, m/s); at the limit:
                // within 0.01 rad (1 mm)
                const double stall = prismatic ? 0.025 * speed : kStallSpeed, atLimit = prismatic ? 1e-3 : 0.01;
                if (!brokenAway_[h] && ((saturated && std::abs(qd) < stall) || std::abs(q - lim) < atLimit))
                {
                    brokenAway_[h] = 1;  // TorqueSwitch: the distal goes on alone
                    // the worm drive keeps the stall preload: hold the servo error (force ~ fingerTorque)
                    lockRef_[h] = q + d->actuator_force[handAct_[h]] / handKp(pj);
                    if (options_.lockProximalOnBreakaway && !prismatic)
                    {
                        m->actuator_forcerange[2 * handAct_[h]] = -options_.spreadTorque;
                        m->actuator_forcerange[2 * handAct_[h] + 1] = options_.spreadTorque;
                    }
                    if (dh >= 0)
                    {
                        distalStart_[dh] = distalRef_[dh];
                        distalStartTime_[dh] = t;
                    }
                }
                if (brokenAway_[h] && options_.lockProximalOnBreakaway)
                    servo(d, h, lockRef_[h], 0.0);
                else
                {
                    double ref = preshape_[h] + closeDir_[h] * speed * tc;
                    double vref = closeDir_[h] * speed;
                    if (syncTime_ > 0.0)
                    {
                        // every finger reaches its planned contact at syncTime_ (as the trajectory's close phase
                        // interpolates the hand), then squeezes on at closeSpeed
                        const double planned = closedHand_[h] - preshape_[h];
                        if (tc < syncTime_)
                        {
                            ref = preshape_[h] + planned * tc / syncTime_;
                            vref = planned / syncTime_;
                        }
                        else
                            ref = closedHand_[h] + closeDir_[h] * speed * (tc - syncTime_);
                    }
                    if ((ref - lim) * closeDir_[h] >= 0.0)
                    {
                        ref = lim;
                        vref = 0.0;
                    }
                    servo(d, h, ref, vref);
                }
                if (dh < 0)
                    continue;
                // distal: coupled to the proximal until breakaway, then its own ramp
                const RobotJoint &dj = model_.joints()[model_.handJoints()[dh]];
                double dref, dvref;
                if (!brokenAway_[h])
                {
                    dref = dj.mimicMultiplier * q + dj.mimicOffset;
                    dvref = dj.mimicMultiplier * qd;
                }
                else
                {
                    dref = distalStart_[dh] + closeDir_[dh] * options_.closeSpeed * (t - distalStartTime_[dh]);
                    dvref = closeDir_[dh] * options_.closeSpeed;
                }
                const double dlim = closeLimit_[dh];
                if ((dref - dlim) * closeDir_[dh] >= 0.0)
                {
                    dref = dlim;
                    dvref = 0.0;
                }
                if (dj.type == JointType::Revolute)
                    dref = std::min(std::max(dref, dj.lower), dj.upper);
                distalRef_[dh] = dref;
                servo(d, dh, dref, dvref);
            }
        }
    }  // namespace physics_detail
}  // namespace ompl_grasp
