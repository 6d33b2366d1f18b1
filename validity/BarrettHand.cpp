#include "ompl_grasp/validity/BarrettHand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    BarrettHand::BarrettHand(CollisionScenePtr scene, int target, double opening)
      : HandModel(std::move(scene), target)
    {
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        if (hand.family != HandFamily::Barrett || hand.fingers.size() != 3 || hand.preshapeJointIds.size() != 1)
            throwError(hand.source, ": BarrettHand needs a barrett description (3 fingers, one spread joint)");
        spreadIndex_ = model.joints()[hand.preshapeJointIds[0]].index;
        for (int k = 0; k < 3; ++k)
        {
            const FingerDescription &fd = hand.fingers[k];
            if (fd.jointIds.size() != 2)
                throwError(hand.source, ": field 'fingers[", k, "].joints': a barrett finger has 2 joints");
            Finger &f = fingers_[k];
            f.proximalJoint = fd.jointIds[0];
            f.distalJoint = fd.jointIds[1];
            f.proximalIndex = model.joints()[f.proximalJoint].index;
            f.distalIndex = model.joints()[f.distalJoint].index;
            f.proximalLink = model.joints()[f.proximalJoint].childLink;
            f.distalLink = model.joints()[f.distalJoint].childLink;
            f.distalRatio = fd.coupling[1] / fd.coupling[0];
            f.proximalGeoms = geomsOfLink(f.proximalLink);
            f.distalGeoms = geomsOfLink(f.distalLink);
        }
        if (!(opening >= 0.0) || !std::isfinite(opening))
            throwError("BarrettHand: the finger opening must be finite and >= 0 (rad), got ", opening);
        opening_ = std::min(opening, hand.maxOpening);
    }

    Eigen::VectorXd BarrettHand::openHand(double spread, double opening) const
    {
        const RobotModel &model = *scene_->robot();
        Eigen::VectorXd q = model.openHand();
        const RobotJoint &sj = model.joints()[model.handJoints()[spreadIndex_]];
        q[spreadIndex_] = std::min(std::max(spread, sj.lower), sj.upper);
        for (const Finger &f : fingers_)
        {
            q[f.proximalIndex] = std::max(q[f.proximalIndex] - opening, model.joints()[f.proximalJoint].lower);
            q[f.distalIndex] = std::max(q[f.distalIndex] - opening * f.distalRatio, model.joints()[f.distalJoint].lower);
        }
        model.applyMimic(q);
        return q;
    }

    Eigen::VectorXd BarrettHand::preshape(double spread) const
    {
        return openHand(spread, opening_);
    }

    Eigen::VectorXd BarrettHand::travelHand() const
    {
        return openHand(0.0, 0.0);
    }

    std::array<Eigen::Vector3d, 3> BarrettHand::knuckles_G(double spread) const
    {
        const RobotModel &model = *scene_->robot();
        RobotData rd(model);
        forwardKinematics(model, rd, ArmVector::Zero(), preshape(spread));
        const Eigen::Isometry3d X_GW = rd.X_WL[model.graspFrame()].inverse();
        std::array<Eigen::Vector3d, 3> out;
        for (int k = 0; k < 3; ++k)
            out[k] = X_GW * rd.X_WL[fingers_[k].proximalLink].translation();
        return out;
    }

    HandGeometry BarrettHand::openGeometry(double circleSpread) const
    {
        const RobotModel &model = *scene_->robot();
        auto corners = [&](const Eigen::VectorXd &q, const std::vector<int> &geoms) { return cornersInG(q, geoms); };
        auto fingerGeoms = [&](int k) { return fingerGeoms_[static_cast<std::size_t>(k)]; };
        HandGeometry out;
        const Eigen::VectorXd open = preshape(0.0);
        // spread 0: F3 (the fixed finger) on one side of the palm axis along G x, F1/F2 on the other
        const std::array<Eigen::Vector3d, 3> knuckles = knuckles_G(0.0);
        const double side = knuckles[2].x() >= 0.0 ? 1.0 : -1.0;
        double inner3 = std::numeric_limits<double>::infinity(), inner12 = std::numeric_limits<double>::infinity();
        double tip = -std::numeric_limits<double>::infinity(), pairY = 0.0;
        for (int k = 0; k < 3; ++k)
        {
            for (const Eigen::Vector3d &c : corners(open, fingerGeoms(k)))
            {
                tip = std::max(tip, c.z());
                if (k != 2)
                    pairY = std::max(pairY, std::abs(c.y()));
            }
            for (const Eigen::Vector3d &c : corners(open, fingers_[static_cast<std::size_t>(k)].distalGeoms))
            {
                if (k == 2)
                    inner3 = std::min(inner3, side * c.x());
                else
                    inner12 = std::min(inner12, -side * c.x());
            }
        }
        if (!(inner3 > 0.0) || !(inner12 > 0.0))
            throwError(model.source(), ": BarrettHand::openGeometry: the open fingers do not straddle the palm axis "
                                       "at spread 0 (inner extents ",
                       inner3, ", ", inner12, " m)");
        double palm = -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d &c : corners(open, palmGeoms_))
            palm = std::max(palm, c.z());
        out.aperture = inner3 + inner12;
        out.fingertipReach = tip;
        out.fingerLength = tip - palm;
        out.pairHalfWidth = pairY;
        // circle preshape: the fingers' inner extent toward the centre of the knuckle circle
        const std::array<Eigen::Vector3d, 3> kc = knuckles_G(circleSpread);
        const Eigen::Vector2d centre = preshapeCentre_G(circleSpread).head<2>();
        double rho = std::numeric_limits<double>::infinity();
        const Eigen::VectorXd circle = preshape(circleSpread);
        for (int k = 0; k < 3; ++k)
        {
            const Eigen::Vector2d u = (kc[k].head<2>() - centre).normalized();
            for (const Eigen::Vector3d &p : corners(circle, fingerGeoms(k)))
                rho = std::min(rho, (p.head<2>() - centre).dot(u));
        }
        out.circleAperture = 2.0 * std::max(rho, 0.0);
        // each finger closes in the plane through its knuckle normal to its flexion axis
        {
            RobotData rd(model);
            forwardKinematics(model, rd, ArmVector::Zero(), circle);
            const Eigen::Isometry3d X_GW = rd.X_WL[model.graspFrame()].inverse();
            double offset = 0.0;
            for (int k = 0; k < 3; ++k)
            {
                const Finger &f = fingers_[static_cast<std::size_t>(k)];
                const RobotJoint &j = model.joints()[f.proximalJoint];
                const Eigen::Vector3d axis = (X_GW.linear() * rd.X_WL[f.proximalLink].linear() * j.axis).normalized();
                const Eigen::Vector3d c(centre.x(), centre.y(), kc[k].z());
                offset = std::max(offset, std::abs(axis.dot(c - kc[k])));
            }
            out.circleMinWidth = 2.0 * offset;
        }
        return out;
    }

    Eigen::Vector3d BarrettHand::preshapeCentre_G(double spread) const
    {
        const std::array<Eigen::Vector3d, 3> p = knuckles_G(spread);
        const Eigen::Vector2d a = p[0].head<2>(), b = p[1].head<2>(), c = p[2].head<2>();
        const Eigen::Vector2d ab = b - a, ac = c - a;
        const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
        if (std::abs(d) < 1e-12)
            return Eigen::Vector3d::Zero();
        const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
        return Eigen::Vector3d(a.x() + (ac.y() * ab2 - ab.y() * ac2) / d, a.y() + (ab.x() * ac2 - ac.x() * ab2) / d,
                               0.0);
    }

    void BarrettHand::placeGeoms(const std::vector<int> &geoms, CollisionData &data) const
    {
        const auto &rg = scene_->robotGeometries();
        for (int g : geoms)
            data.X_WG[g] = data.robot.X_WL[rg[g].link] * rg[g].X_LS;
    }

    void BarrettHand::placeFinger(const Finger &f, const Eigen::VectorXd &qHand, HandCloseData &data) const
    {
        const RobotModel &model = *scene_->robot();
        auto &X = data.collision.robot.X_WL;
        const RobotJoint &pj = model.joints()[f.proximalJoint];
        const RobotJoint &dj = model.joints()[f.distalJoint];
        X[f.proximalLink] = X[pj.parentLink] * jointTransform(pj, qHand[f.proximalIndex]);
        X[f.distalLink] = X[f.proximalLink] * jointTransform(dj, qHand[f.distalIndex]);
        placeGeoms(f.proximalGeoms, data.collision);
        placeGeoms(f.distalGeoms, data.collision);
    }

    bool BarrettHand::close(const ArmVector &qArm, double spread, const HandCloseOptions &options,
                            HandCloseData &data, HandCloseResult &result) const
    {
        const RobotModel &model = *scene_->robot();
        result.contacts.clear();
        result.obstacleHit = result.penetrating = result.interrupted = false;
        result.steps = 0;
        result.reason.clear();
        result.qHand = preshape(spread);
        Eigen::VectorXd &q = result.qHand;
        updateRobotGeometry(*scene_, data.collision, qArm, q);

        // The open hand must start free of the target and of obstacles.
        if (openHandBlocked(options, data, result))
            return false;

        bool proxMoving[3] = {true, true, true}, distMoving[3] = {true, true, true};
        const double step = options.step > 0.0 ? options.step : 0.02;
        const double tol = options.refineTolerance > 0.0 ? options.refineTolerance : 1e-3;
        while (true)
        {
            bool any = false;
            for (int k = 0; k < 3; ++k)
                any = any || proxMoving[k] || distMoving[k];
            if (!any)
                break;
            if (options.interrupted && options.interrupted())
            {
                result.interrupted = true;
                result.reason = "interrupted";
                return false;
            }
            ++result.steps;
            for (int k = 0; k < 3; ++k)
            {
                if (!proxMoving[k] && !distMoving[k])
                    continue;
                const Finger &f = fingers_[k];
                const RobotJoint &pj = model.joints()[f.proximalJoint];
                const RobotJoint &dj = model.joints()[f.distalJoint];
                const double qp0 = q[f.proximalIndex], qd0 = q[f.distalIndex];
                const double dp = proxMoving[k] ? std::min(step, pj.upper - qp0) : 0.0;
                const double dd =
                    distMoving[k] ? std::min(proxMoving[k] ? step * f.distalRatio : step, dj.upper - qd0) : 0.0;
                auto blockedAt = [&](double t, bool &pBlocked, bool &dBlocked, bool &obs) {
                    q[f.proximalIndex] = qp0 + t * dp;
                    q[f.distalIndex] = qd0 + t * dd;
                    placeFinger(f, q, data);
                    pBlocked = dp > 0.0 && linkBlocked(f.proximalGeoms, options, data, obs);
                    dBlocked = linkBlocked(f.distalGeoms, options, data, obs);
                    return pBlocked || dBlocked;
                };
                bool pB = false, dB = false, obs = false;
                if (!blockedAt(1.0, pB, dB, obs))
                {
                    if (proxMoving[k] && q[f.proximalIndex] >= pj.upper - 1e-12)
                        proxMoving[k] = false;
                    if (distMoving[k] && q[f.distalIndex] >= dj.upper - 1e-12)
                        distMoving[k] = false;
                    if (dp <= 0.0 && dd <= 0.0)
                        proxMoving[k] = distMoving[k] = false;
                    continue;
                }
                // Bisect for the last free fraction of this step.
                double lo = 0.0, hi = 1.0;
                const double span = std::max(std::abs(dp), std::abs(dd));
                while ((hi - lo) * span > tol)
                {
                    const double mid = 0.5 * (lo + hi);
                    bool a = false, b = false, o = false;
                    if (blockedAt(mid, a, b, o))
                    {
                        hi = mid;
                        pB = a;
                        dB = b;
                        obs = o;
                    }
                    else
                        lo = mid;
                }
                bool a = false, b = false, o = false;
                blockedAt(lo, a, b, o);
                if (obs)
                    result.obstacleHit = true;
                if (dB)
                    proxMoving[k] = distMoving[k] = false;  // blocked distal stalls the finger
                else if (pB && description().breakaway)
                    proxMoving[k] = false;  // breakaway: the distal keeps closing
                else if (pB)
                    proxMoving[k] = distMoving[k] = false;  // no TorqueSwitch: the finger stops
            }
        }
        // Contacts: every contact link within contactDistance of the target.
        collectContacts(options, data, result);
        if (result.obstacleHit)
            result.reason = "a finger stopped at an obstacle";
        return true;
    }

}  // namespace ompl_grasp
