#include "ompl_grasp/goals/PostGraspMotion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    void PostGraspOptions::validate() const
    {
        auto check = [](double v, bool positive, const char *field) {
            if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
                throwError("PostGraspOptions.", field, " must be finite and ", positive ? "> 0" : ">= 0", ", got ", v);
        };
        check(liftHeight, true, "liftHeight");
        check(minLiftHeight, false, "minLiftHeight");
        check(liftClearance, false, "liftClearance");
        check(retreatStep, true, "retreatStep");
        check(raiseClearance, false, "raiseClearance");
        check(maxRetreat, false, "maxRetreat");
        check(cartesianStep, true, "cartesianStep");
        check(jointResolution, true, "jointResolution");
        check(supportRelease, false, "supportRelease");
        check(pathTolerance, true, "pathTolerance");
        if (minLiftHeight > liftHeight)
            throwError("PostGraspOptions.minLiftHeight (", minLiftHeight, ") must not exceed liftHeight (", liftHeight,
                       ")");
        attach.validate();
    }

    void PostGraspMotion::clear()
    {
        ok = false;
        reason.clear();
        liftHeight = retreatDistance = raiseHeight = 0.0;
        retreatDirection.setZero();
        lift.clear();
        retreat.clear();
        raise.clear();
    }

    namespace
    {
        struct Walker
        {
            const PostGraspContext &c;
            CollisionData &data;
            RobotData &robot;
            ompl::RNG &rng;
            const Eigen::VectorXd &qHand;
            const PostGraspOptions &o;
            std::string blocked;  ///< why the last walk stopped short

            /** The straight joint segment a -> b: inside the limits and collision-free (robot and held object);
                supports are checked once the lift height (interpolated from ha to hb) passes supportRelease. */
            bool segmentFree(const ArmVector &a, const ArmVector &b, double ha, double hb)
            {
                const RobotModel &model = *c.scene->robot();
                const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / o.jointResolution)));
                for (int k = 1; k <= n; ++k)
                {
                    const double t = static_cast<double>(k) / n;
                    const ArmVector q = a + (b - a) * t;
                    if (!model.withinArmLimits(q))
                    {
                        blocked = "joint limits";
                        return false;
                    }
                    CollisionReport report;
                    const bool supports =
                        ha + (hb - ha) * t >= o.supportRelease + (c.held ? c.held->supportDepth : 0.0);
                    const bool hit = c.held ? inCollisionHolding(*c.scene, data, *c.held, q, qHand, supports, &report)
                                            : inCollision(*c.scene, data, q, qHand, &report);
                    if (hit)
                    {
                        blocked = report.describe(*c.scene);
                        return false;
                    }
                }
                return true;
            }

            /** Move the grasp frame from its pose X0 (at chain.back()) along unit \a d by up to \a length in
                cartesianStep steps, appending each free waypoint to \a chain (and its travelled distance to
                \a travelled); returns the distance reached. \a liftBase / \a liftSlope give the lift height of a
                waypoint at distance s (liftBase + liftSlope s) for the support rule. */
            double walk(const Eigen::Isometry3d &X0, const Eigen::Vector3d &d, double length, double liftBase,
                        double liftSlope, std::vector<ArmVector> &chain, std::vector<double> &travelled)
            {
                const RobotModel &model = *c.scene->robot();
                const int steps = std::max(1, static_cast<int>(std::ceil(length / o.cartesianStep - 1e-9)));
                double reached = 0.0;
                blocked.clear();
                for (int k = 1; k <= steps; ++k)
                {
                    const double s = std::min(length, o.cartesianStep * k);
                    IkRequest req;
                    req.X_WF = X0;
                    req.X_WF.translation() += d * s;
                    const ArmVector seed = chain.back();
                    req.seed = &seed;
                    req.maxAttempts = 1;
                    req.reach = c.reach;
                    if (c.analytic && c.analytic->valid)
                    {
                        req.analytic = c.analytic;
                        req.maxSeedDistance = 0.5;  // rad per step: the same IK branch, no reconfiguration
                    }
                    IkResult res;
                    if (!solveIk(model, robot, req, rng, res))
                    {
                        std::ostringstream os;
                        os << "IK failed (" << res.positionError * 1000.0 << " mm off)";
                        blocked = os.str();
                        break;
                    }
                    if (!segmentFree(seed, res.q, liftBase + liftSlope * reached, liftBase + liftSlope * s))
                        break;
                    chain.push_back(res.q);
                    travelled.push_back(s);
                    reached = s;
                }
                return reached;
            }

            /** Largest deviation (m) of the grasp frame from the straight Cartesian line p_a -> p_b along the joint
                segment a -> b, orientation counted at 0.05 m per rad. */
            double deviation(const ArmVector &a, const ArmVector &b, const Eigen::Vector3d &pa, const Eigen::Vector3d &pb,
                             const Eigen::Matrix3d &R0)
            {
                const RobotModel &model = *c.scene->robot();
                const Eigen::Vector3d line = pb - pa;
                const double len2 = std::max(line.squaredNorm(), 1e-18);
                double worst = 0.0;
                constexpr int kSamples = 8;
                for (int k = 1; k < kSamples; ++k)
                {
                    const ArmVector q = a + (b - a) * (static_cast<double>(k) / kSamples);
                    armForwardKinematics(model, robot, q);
                    const Eigen::Isometry3d &X = framePose(robot, model.graspFrame());
                    const Eigen::Vector3d v = X.translation() - pa;
                    const double t = std::clamp(v.dot(line) / len2, 0.0, 1.0);
                    const double angle = Eigen::AngleAxisd(X.linear() * R0.transpose()).angle();
                    worst = std::max(worst, std::max((v - line * t).norm(), 0.05 * angle));
                }
                return worst;
            }

            /** The fewest waypoints of \a chain (kept: first and last) whose straight joint segments stay within
                pathTolerance of the Cartesian line and are free (checked again: the thinned segment is what runs). */
            std::vector<ArmVector> thin(const std::vector<ArmVector> &chain, const std::vector<double> &heights)
            {
                if (!o.thin)
                    return chain;
                const RobotModel &model = *c.scene->robot();
                std::vector<Eigen::Vector3d> p(chain.size());
                Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
                for (std::size_t i = 0; i < chain.size(); ++i)
                {
                    armForwardKinematics(model, robot, chain[i]);
                    p[i] = framePose(robot, model.graspFrame()).translation();
                    if (i == 0)
                        R0 = framePose(robot, model.graspFrame()).linear();
                }
                std::vector<ArmVector> out{chain.front()};
                std::size_t i = 0;
                while (i + 1 < chain.size())
                {
                    std::size_t next = i + 1;
                    for (std::size_t j = chain.size() - 1; j > i + 1; --j)
                        if (deviation(chain[i], chain[j], p[i], p[j], R0) <= o.pathTolerance &&
                            segmentFree(chain[i], chain[j], heights[i], heights[j]))
                        {
                            next = j;
                            break;
                        }
                    out.push_back(chain[next]);
                    i = next;
                }
                return out;
            }
        };
    }  // namespace

    bool planPostGrasp(const PostGraspContext &context, CollisionData &data, RobotData &robot, ompl::RNG &rng,
                       const ArmVector &qGrasp, const Eigen::VectorXd &qHand, const PostGraspOptions &options,
                       PostGraspMotion &out)
    {
        out.clear();
        if (!context.scene)
            throwError("planPostGrasp: PostGraspContext.scene is null");
        const RobotModel &model = *context.scene->robot();
        Walker w{context, data, robot, rng, qHand, options, {}};
        armForwardKinematics(model, robot, qGrasp);
        const Eigen::Isometry3d X_WG0 = framePose(robot, model.graspFrame());
        const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();

        // free height (m, up to liftClearance) above the grasp frame at X_end (arm at q_end, \a height over the grasp):
        // a lift or a raise ends liftClearance below what is above it (in a cupboard the full lift or raise may
        // otherwise end just under the top board, where the simulated object, a few mm off its planned pose, touches)
        auto freeAbove = [&](const Eigen::Isometry3d &X_end, const ArmVector &q_end, double height) {
            if (!(options.liftClearance > 0.0))
                return 0.0;
            std::vector<ArmVector> probe{q_end};
            std::vector<double> ph{height};
            return w.walk(X_end, up, options.liftClearance, height, 1.0, probe, ph);
        };

        // lift: as high as is free, at most liftHeight, keeping liftClearance below what stopped it
        std::vector<ArmVector> chain{qGrasp};
        std::vector<double> heights{0.0};
        double reached = w.walk(X_WG0, up, options.liftHeight, 0.0, 1.0, chain, heights);
        bool fullLift = reached >= options.liftHeight - 1e-9;
        if (fullLift)
        {
            Eigen::Isometry3d X_top = X_WG0;
            X_top.translation() += up * options.liftHeight;
            const double above = freeAbove(X_top, chain.back(), options.liftHeight);
            if (above < options.liftClearance - 1e-9)
            {
                fullLift = false;
                reached = options.liftHeight + above;
            }
        }
        double lift = fullLift ? options.liftHeight : reached - options.liftClearance;
        if (!fullLift)
            while (chain.size() > 1 && heights.back() > lift + 1e-9)
            {
                chain.pop_back();
                heights.pop_back();
            }
        lift = heights.back();
        if (lift < options.minLiftHeight - 1e-9 || (chain.size() < 2 && options.minLiftHeight > 0.0))
        {
            std::ostringstream os;
            os << "no clearance to lift: " << reached * 100.0 << " cm free above the grasp ("
               << (w.blocked.empty() ? std::string("limit") : w.blocked) << "), "
               << (options.minLiftHeight + (fullLift ? 0.0 : options.liftClearance)) * 100.0 << " cm needed";
            out.reason = os.str();
            return false;
        }
        out.liftHeight = lift;
        out.lift = chain.size() > 1 ? w.thin(chain, heights) : std::vector<ArmVector>();
        if (fullLift)
        {
            out.ok = true;
            return true;
        }

        // retreat along -z of the grasp frame (never downwards), trying the raise after every retreatStep
        Eigen::Vector3d d = -X_WG0.linear().col(2);
        if (d.z() < 0.0)
            d.z() = 0.0;
        if (d.norm() < 1e-6)
        {
            out.reason = "lift limited to " + std::to_string(lift) + " m and no retreat direction";
            return false;
        }
        d.normalize();
        out.retreatDirection = d;
        Eigen::Isometry3d X_lift = X_WG0;
        X_lift.translation().z() += lift;
        std::vector<ArmVector> back{chain.back()};
        std::vector<double> travelled{0.0};
        std::string raiseBlocked;
        auto clearAbove = [&](const Eigen::Isometry3d &X_end, const ArmVector &q_end, double height) {
            return freeAbove(X_end, q_end, height) >= options.liftClearance - 1e-9;
        };
        for (double s = 0.0; s < options.maxRetreat - 1e-9;)
        {
            const double target = std::min(options.maxRetreat, s + options.retreatStep);
            Eigen::Isometry3d X_s = X_lift;
            X_s.translation() += d * s;
            std::vector<double> local{0.0};
            std::vector<ArmVector> part{back.back()};
            const double got = w.walk(X_s, d, target - s, lift, 0.0, part, local);
            for (std::size_t k = 1; k < part.size(); ++k)
            {
                back.push_back(part[k]);
                travelled.push_back(s + local[k]);
            }
            if (got < target - s - 1e-9)
            {
                std::ostringstream os;
                os << "retreat blocked after " << (s + got) * 100.0 << " cm (" << w.blocked << "); raise " << raiseBlocked;
                out.reason = os.str();
                return false;
            }
            s = target;
            Eigen::Isometry3d X_r = X_lift;
            X_r.translation() += d * s;
            // up to liftHeight above the grasp pose (a retreat axis that points up has climbed part of it)
            const double raiseLength = X_WG0.translation().z() + options.liftHeight - X_r.translation().z();
            if (raiseLength <= 1e-9)
            {
                out.retreatDistance = s;
                out.retreat = w.thin(back, std::vector<double>(back.size(), lift));
                out.ok = true;
                return true;
            }
            std::vector<ArmVector> rise{back.back()};
            std::vector<double> rh{lift};
            const double up2 = w.walk(X_r, up, raiseLength, lift, 1.0, rise, rh);  // rh: distances, >= lift anyway
            Eigen::Isometry3d X_top = X_r;
            X_top.translation() += up * raiseLength;
            if (up2 >= raiseLength - 1e-9 && clearAbove(X_top, rise.back(), lift + raiseLength))
            {
                // the first free raise grazes what blocked the one before: retreat raiseClearance further when that
                // and the raise from there are free too (the simulated object sits a few mm off the planned pose)
                const double extra = std::min(options.raiseClearance, options.maxRetreat - s);
                if (extra > 1e-9)
                {
                    std::vector<ArmVector> part{back.back()};
                    std::vector<double> local{0.0};
                    Eigen::Isometry3d X_e = X_r;
                    X_e.translation() += d * extra;
                    std::vector<ArmVector> rise2;
                    std::vector<double> rh2{lift};
                    const double raise2 = X_WG0.translation().z() + options.liftHeight - X_e.translation().z();
                    if (w.walk(X_r, d, extra, lift, 0.0, part, local) >= extra - 1e-9 && raise2 > 1e-9)
                    {
                        rise2.push_back(part.back());
                        Eigen::Isometry3d X_top2 = X_e;
                        X_top2.translation() += up * raise2;
                        if (w.walk(X_e, up, raise2, lift, 1.0, rise2, rh2) >= raise2 - 1e-9 &&
                            clearAbove(X_top2, rise2.back(), lift + raise2))
                        {
                            for (std::size_t k = 1; k < part.size(); ++k)
                                back.push_back(part[k]);
                            out.retreatDistance = s + extra;
                            out.retreat = w.thin(back, std::vector<double>(back.size(), lift));
                            out.raiseHeight = raise2;
                            out.raise = w.thin(rise2, rh2);
                            out.ok = true;
                            return true;
                        }
                    }
                }
                out.retreatDistance = s;
                out.retreat = w.thin(back, std::vector<double>(back.size(), lift));
                out.raiseHeight = raiseLength;  // the lift, the retreat's climb and this make liftHeight
                out.raise = w.thin(rise, rh);
                out.ok = true;
                return true;
            }
            raiseBlocked = w.blocked;
        }
        std::ostringstream os;
        os << "no free raise within " << options.maxRetreat * 100.0 << " cm of retreat (last: " << raiseBlocked << ")";
        out.reason = os.str();
        return false;
    }
}  // namespace ompl_grasp
