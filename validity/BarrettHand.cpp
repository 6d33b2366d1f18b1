#include "ompl_grasp/validity/BarrettHand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/Broadphase.h"
#include "ompl_grasp/validity/detail/NearestPoints.h"

namespace ompl_grasp
{
    namespace
    {
        int jointByName(const RobotModel &model, const std::string &name)
        {
            for (std::size_t j = 0; j < model.joints().size(); ++j)
                if (model.joints()[j].name == name)
                    return static_cast<int>(j);
            throwError(model.source(), ": BarrettHand needs joint '", name, "'");
        }

        std::vector<int> geomsOfLink(const CollisionScene &scene, int link)
        {
            std::vector<int> out;
            for (std::size_t g = 0; g < scene.robotGeometries().size(); ++g)
                if (scene.robotGeometries()[g].link == link)
                    out.push_back(static_cast<int>(g));
            return out;
        }

    }  // namespace

    HandCloseData::HandCloseData(const CollisionScene &scene) : collision(scene)
    {
        collision.distanceRequest.enable_nearest_points = true;
        // No signed distance: for touching/penetrating pairs FCL 0.7 would run libccd's EPA, whose
        // assertions abort on some ellipsoid/convex configurations. Closing leaves stopped links just
        // outside the target (bisection), so plain GJK distances suffice.
        collision.distanceRequest.enable_signed_distance = false;
        result.contacts.reserve(16);
    }

    BarrettHand::BarrettHand(CollisionScenePtr scene, int target) : scene_(std::move(scene)), target_(target)
    {
        if (!scene_)
            throwError("BarrettHand: null collision scene");
        if (target_ < 0 || target_ >= static_cast<int>(scene_->objects().size()))
            throwError("BarrettHand: target index ", target_, " out of range (scene has ", scene_->objects().size(),
                       " objects)");
        const RobotModel &model = *scene_->robot();
        spreadIndex_ = model.joints()[jointByName(model, "bh_j11")].index;
        jointByName(model, "bh_j21");
        palmLink_ = model.requireLink("bh_palm");
        palmGeoms_ = geomsOfLink(*scene_, palmLink_);
        const char *prox[3] = {"bh_j12", "bh_j22", "bh_j32"};
        const char *dist[3] = {"bh_j13", "bh_j23", "bh_j33"};
        for (int k = 0; k < 3; ++k)
        {
            Finger &f = fingers_[k];
            f.proximalJoint = jointByName(model, prox[k]);
            f.distalJoint = jointByName(model, dist[k]);
            f.proximalIndex = model.joints()[f.proximalJoint].index;
            f.distalIndex = model.joints()[f.distalJoint].index;
            f.proximalLink = model.joints()[f.proximalJoint].childLink;
            f.distalLink = model.joints()[f.distalJoint].childLink;
            if (model.joints()[f.distalJoint].parentLink != f.proximalLink)
                throwError(model.source(), ": BarrettHand: joint '", dist[k], "' must follow '", prox[k], "'");
            f.proximalGeoms = geomsOfLink(*scene_, f.proximalLink);
            f.distalGeoms = geomsOfLink(*scene_, f.distalLink);
        }
        for (std::size_t g = 0; g < scene_->objectGeometries().size(); ++g)
        {
            const ObjectGeometry &og = scene_->objectGeometries()[g];
            if (og.object == target_)
                targetGeoms_.push_back(static_cast<int>(g));
            else if (scene_->objectMode(og.object) == ObjectMode::Obstacle)
                obstacleGeoms_.push_back(static_cast<int>(g));
        }
        if (targetGeoms_.empty())
            throwError("BarrettHand: target '", scene_->objects()[target_].id, "' has no collision geometry");
    }

    int BarrettHand::fingerOfLink(int link) const
    {
        for (int f = 0; f < 3; ++f)
            if (link >= 0 && (fingers_[f].proximalLink == link || fingers_[f].distalLink == link))
                return f;
        return -1;
    }

    bool BarrettHand::isHandLink(int link) const
    {
        if (link == palmLink_)
            return true;
        for (const Finger &f : fingers_)
            if (link == f.proximalLink || link == f.distalLink)
                return true;
        return false;
    }

    Eigen::VectorXd BarrettHand::preshape(double spread) const
    {
        Eigen::VectorXd q = scene_->robot()->openHand();
        const RobotJoint &sj = scene_->robot()->joints()[scene_->robot()->handJoints()[spreadIndex_]];
        q[spreadIndex_] = std::min(std::max(spread, sj.lower), sj.upper);
        scene_->robot()->applyMimic(q);
        return q;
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

    void HandGeometry::validate() const
    {
        const std::pair<const char *, double> fields[] = {{"aperture", aperture},
                                                          {"fingertipReach", fingertipReach},
                                                          {"fingerLength", fingerLength},
                                                          {"pairHalfWidth", pairHalfWidth}};
        for (const auto &f : fields)
            if (!std::isfinite(f.second) || !(f.second > 0.0))
                throwError("HandGeometry.", f.first, " must be finite and > 0 (m), got ", f.second);
        if (!std::isfinite(circleAperture) || circleAperture < 0.0)
            throwError("HandGeometry.circleAperture must be finite and >= 0 (m), got ", circleAperture);
        if (fingerLength < fingertipReach)
            throwError("HandGeometry.fingerLength must be >= fingertipReach (the palm is not past G), got ",
                       fingerLength, " < ", fingertipReach);
    }

    HandGeometry BarrettHand::openGeometry(double circleSpread) const
    {
        const RobotModel &model = *scene_->robot();
        const auto &rg = scene_->robotGeometries();
        RobotData rd(model);
        // corners (in G) of the bounding boxes of \a geoms with the hand at \a q
        auto corners = [&](const Eigen::VectorXd &q, const std::vector<int> &geoms) {
            forwardKinematics(model, rd, ArmVector::Zero(), q);
            const Eigen::Isometry3d X_GW = rd.X_WL[model.graspFrame()].inverse();
            std::vector<Eigen::Vector3d> out;
            for (int g : geoms)
            {
                const Eigen::Isometry3d X_GS = X_GW * rd.X_WL[rg[g].link] * rg[g].X_LS;
                const Eigen::Vector3d &h = rg[g].halfExtents;
                for (int c = 0; c < 8; ++c)
                    out.push_back(X_GS * Eigen::Vector3d((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                                                         (c & 4) ? h.z() : -h.z()));
            }
            return out;
        };
        auto fingerGeoms = [&](int k) {
            std::vector<int> g = fingers_[k].proximalGeoms;
            g.insert(g.end(), fingers_[k].distalGeoms.begin(), fingers_[k].distalGeoms.end());
            return g;
        };
        HandGeometry out;
        const Eigen::VectorXd open = preshape(0.0);
        // spread 0: F3 (the fixed finger) on one side of the palm axis along G x, F1/F2 on the other
        const std::array<Eigen::Vector3d, 3> knuckles = knuckles_G(0.0);
        const double side = knuckles[2].x() >= 0.0 ? 1.0 : -1.0;
        double inner3 = std::numeric_limits<double>::infinity(), inner12 = std::numeric_limits<double>::infinity();
        double tip = -std::numeric_limits<double>::infinity(), pairY = 0.0;
        for (int k = 0; k < 3; ++k)
            for (const Eigen::Vector3d &c : corners(open, fingerGeoms(k)))
            {
                tip = std::max(tip, c.z());
                if (k == 2)
                    inner3 = std::min(inner3, side * c.x());
                else
                {
                    inner12 = std::min(inner12, -side * c.x());
                    pairY = std::max(pairY, std::abs(c.y()));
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
        const Eigen::Vector2d a = kc[0].head<2>(), b = kc[1].head<2>(), c = kc[2].head<2>();
        const Eigen::Vector2d ab = b - a, ac = c - a;
        const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        if (std::abs(d) > 1e-12)
            centre = a + Eigen::Vector2d((ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
                                         (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d);
        double rho = std::numeric_limits<double>::infinity();
        const Eigen::VectorXd circle = preshape(circleSpread);
        for (int k = 0; k < 3; ++k)
        {
            const Eigen::Vector2d u = (kc[k].head<2>() - centre).normalized();
            for (const Eigen::Vector3d &p : corners(circle, fingerGeoms(k)))
                rho = std::min(rho, (p.head<2>() - centre).dot(u));
        }
        out.circleAperture = 2.0 * std::max(rho, 0.0);
        return out;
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

    bool BarrettHand::linkBlocked(const std::vector<int> &geoms, const HandCloseOptions &options,
                                  HandCloseData &data, bool &obstacle) const
    {
        constexpr double kDistanceMargin = 1e-5;  // m, against rounding in the target's distance bound
        const auto &rg = scene_->robotGeometries();
        const auto &og = scene_->objectGeometries();
        CollisionData &cd = data.collision;
        for (int g : geoms)
        {
            const Eigen::Vector3d c = cd.X_WG[g].translation();
            bool nearTarget = true;
            if (options.targetDistance)
            {
                nearTarget = false;
                for (const Eigen::Vector3d &p : rg[g].coverCentres)
                    if (!(options.targetDistance(cd.X_WG[g] * p) > rg[g].coverRadius + kDistanceMargin))
                    {
                        nearTarget = true;
                        break;
                    }
            }
            for (int o : targetGeoms_)
            {
                if (!nearTarget || !detail::sphereOverlapsBox(c, rg[g].radius, og[o].aabb))
                    continue;
                cd.result.clear();
                fcl::collide(rg[g].geometry.get(), cd.X_WG[g], og[o].geometry.get(), og[o].X_WS, cd.request, cd.result);
                if (cd.result.isCollision())
                    return true;
            }
            for (int o : obstacleGeoms_)
            {
                if (!detail::sphereOverlapsBox(c, rg[g].radius, og[o].aabb))
                    continue;
                cd.result.clear();
                fcl::collide(rg[g].geometry.get(), cd.X_WG[g], og[o].geometry.get(), og[o].X_WS, cd.request, cd.result);
                if (cd.result.isCollision())
                {
                    obstacle = true;
                    return true;
                }
            }
        }
        return false;
    }

    bool BarrettHand::addContact(int link, const std::vector<int> &geoms, const HandCloseOptions &options,
                                 HandCloseData &data, std::vector<Contact> &contacts) const
    {
        const auto &rg = scene_->robotGeometries();
        const auto &og = scene_->objectGeometries();
        CollisionData &cd = data.collision;
        double best = std::numeric_limits<double>::infinity();
        Eigen::Vector3d pLink = Eigen::Vector3d::Zero(), pObj = Eigen::Vector3d::Zero(), center = Eigen::Vector3d::Zero();
        for (int g : geoms)
            for (int o : targetGeoms_)
            {
                if (!detail::sphereOverlapsBox(cd.X_WG[g].translation(), rg[g].radius + options.contactDistance, og[o].aabb))
                    continue;
                cd.distanceResult.clear();
                const double d = fcl::distance(rg[g].geometry.get(), cd.X_WG[g], og[o].geometry.get(), og[o].X_WS,
                                               cd.distanceRequest, cd.distanceResult);
                Eigen::Vector3d a, b;
                if (d < best && detail::nearestPointsWorld(cd.distanceResult, og[o].kind == ObjectGeometryKind::Mesh,
                                                           cd.X_WG[g], og[o].X_WS, d, a, b))
                {
                    best = d;
                    pLink = a;
                    pObj = b;
                    center = og[o].X_WS.translation();
                }
            }
        // best <= 0: touching or penetrating; without signed distance FCL gives no nearest points then, so
        // such a (rare, tolerance-level) link is not reported as a contact.
        if (!(best < options.contactDistance) || !(best > 0.0) || !pObj.allFinite() || !pLink.allFinite())
            return false;
        Contact c;
        c.position = pObj;
        c.mu = options.mu;
        c.link = link;
        if (options.inwardNormal)
            c.normal = options.inwardNormal(pObj);
        else if (best > 1e-7)
            c.normal = (pObj - pLink).normalized();
        else
            c.normal = (center - pObj).normalized();
        if (!c.normal.allFinite() || c.normal.norm() < 0.5)
            return false;
        contacts.push_back(c);
        return true;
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
        bool obstacle = false;
        if (linkBlocked(palmGeoms_, options, data, obstacle))
        {
            result.penetrating = true;
            result.reason = obstacle ? "open hand (palm) penetrates an obstacle" : "open hand (palm) penetrates the target";
            return false;
        }
        for (const Finger &f : fingers_)
            if (linkBlocked(f.proximalGeoms, options, data, obstacle) ||
                linkBlocked(f.distalGeoms, options, data, obstacle))
            {
                result.penetrating = true;
                result.reason = obstacle ? "open hand (finger) penetrates an obstacle" : "open hand (finger) penetrates the target";
                return false;
            }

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
                const double dd = distMoving[k] ? std::min(proxMoving[k] ? step / 3.0 : step, dj.upper - qd0) : 0.0;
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
                else if (pB)
                    proxMoving[k] = false;  // breakaway: the distal keeps closing
            }
        }
        // Contacts: every hand link within contactDistance of the target.
        addContact(palmLink_, palmGeoms_, options, data, result.contacts);
        for (const Finger &f : fingers_)
        {
            addContact(f.proximalLink, f.proximalGeoms, options, data, result.contacts);
            addContact(f.distalLink, f.distalGeoms, options, data, result.contacts);
        }
        if (result.obstacleHit)
            result.reason = "a finger stopped at an obstacle";
        return true;
    }

    Eigen::MatrixXd BarrettHand::contactJacobian(const std::vector<Contact> &contacts, ContactModel model,
                                                 const HandCloseData &data) const
    {
        const RobotModel &robot = *scene_->robot();
        const int rows = model == ContactModel::SoftFinger ? 4 : 3;
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows * static_cast<int>(contacts.size()), 3);
        const auto &X = data.collision.robot.X_WL;
        for (std::size_t i = 0; i < contacts.size(); ++i)
        {
            const Contact &c = contacts[i];
            const Eigen::Matrix3d R = contactFrame(c);
            for (int k = 0; k < 3; ++k)
            {
                const Finger &f = fingers_[k];
                if (c.link != f.proximalLink && c.link != f.distalLink)
                    continue;
                const RobotJoint &pj = robot.joints()[f.proximalJoint];
                const RobotJoint &dj = robot.joints()[f.distalJoint];
                const Eigen::Vector3d ap = X[f.proximalLink].linear() * pj.axis;
                Eigen::Vector3d v = ap.cross(c.position - X[f.proximalLink].translation());
                Eigen::Vector3d w = ap;
                if (c.link == f.distalLink)
                {
                    const Eigen::Vector3d ad = X[f.distalLink].linear() * dj.axis;
                    v += ad.cross(c.position - X[f.distalLink].translation()) / 3.0;
                    w += ad / 3.0;
                }
                J.block<3, 1>(rows * static_cast<int>(i), k) = R.transpose() * v;
                if (rows == 4)
                    J(rows * static_cast<int>(i) + 3, k) = R.col(0).dot(w);
            }
        }
        return J;
    }
}  // namespace ompl_grasp
