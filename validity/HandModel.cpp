#include "ompl_grasp/validity/HandModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/BarrettHand.h"
#include "ompl_grasp/validity/MultiFingerHand.h"
#include "ompl_grasp/validity/ParallelJawHand.h"
#include "ompl_grasp/validity/detail/Broadphase.h"
#include "ompl_grasp/validity/detail/NearestPoints.h"

namespace ompl_grasp
{
    HandCloseData::HandCloseData(const CollisionScene &scene) : collision(scene)
    {
        collision.distanceRequest.enable_nearest_points = true;
        // No signed distance: for touching/penetrating pairs FCL 0.7 would run libccd's EPA, whose
        // assertions abort on some ellipsoid/convex configurations. Closing leaves stopped links just
        // outside the target (bisection), so plain GJK distances suffice.
        collision.distanceRequest.enable_signed_distance = false;
        result.contacts.reserve(16);
    }

    HandModel::HandModel(CollisionScenePtr scene, int target) : scene_(std::move(scene)), target_(target)
    {
        if (!scene_)
            throwError("HandModel: null collision scene");
        if (target_ < 0 || target_ >= static_cast<int>(scene_->objects().size()))
            throwError("HandModel: target index ", target_, " out of range (scene has ", scene_->objects().size(),
                       " objects)");
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        if (hand.palmLinkId < 0 || hand.fingers.empty())
            throwError(model.source(), ": the robot has no hand description (no '<robot>.hand.yaml' beside the URDF, "
                                       "and no BH8-280 links for the built-in one; docs/ROBOT.md)");
        linkGeoms_.assign(model.links().size(), {});
        for (std::size_t g = 0; g < scene_->robotGeometries().size(); ++g)
            linkGeoms_[static_cast<std::size_t>(scene_->robotGeometries()[g].link)].push_back(static_cast<int>(g));
        palmGeoms_ = linkGeoms_[static_cast<std::size_t>(hand.palmLinkId)];
        for (const FingerDescription &f : hand.fingers)
        {
            std::vector<int> geoms;
            for (int l : f.linkIds)
                geoms.insert(geoms.end(), linkGeoms_[static_cast<std::size_t>(l)].begin(),
                             linkGeoms_[static_cast<std::size_t>(l)].end());
            fingerGeoms_.push_back(geoms);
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
            throwError("HandModel: target '", scene_->objects()[target_].id, "' has no collision geometry");
    }

    std::vector<int> HandModel::geomsOfLink(int link) const
    {
        return linkGeoms_[static_cast<std::size_t>(link)];
    }

    Eigen::Vector3d HandModel::preshapeCentre_G(double) const
    {
        return Eigen::Vector3d::Zero();
    }

    int HandModel::fingerOfLink(int link) const
    {
        const auto &fingers = description().fingers;
        for (std::size_t f = 0; f < fingers.size(); ++f)
            for (int l : fingers[f].linkIds)
                if (link >= 0 && l == link)
                    return static_cast<int>(f);
        return -1;
    }

    bool HandModel::isHandLink(int link) const
    {
        return link >= 0 && (link == description().palmLinkId || fingerOfLink(link) >= 0);
    }

    void HandModel::placeFinger(int f, const Eigen::VectorXd &qHand, HandCloseData &data) const
    {
        const RobotModel &model = *scene_->robot();
        auto &X = data.collision.robot.X_WL;
        for (int l : description().fingers[static_cast<std::size_t>(f)].linkIds)
        {
            const RobotJoint &j = model.joints()[static_cast<std::size_t>(model.links()[l].parentJoint)];
            X[l] = X[j.parentLink] * jointTransform(j, j.type == JointType::Fixed ? 0.0 : qHand[j.index]);
        }
        const auto &rg = scene_->robotGeometries();
        for (int g : fingerGeoms_[static_cast<std::size_t>(f)])
            data.collision.X_WG[g] = X[rg[g].link] * rg[g].X_LS;
    }

    std::vector<Eigen::Vector3d> HandModel::cornersInG(const Eigen::VectorXd &qHand, const std::vector<int> &geoms) const
    {
        const RobotModel &model = *scene_->robot();
        const auto &rg = scene_->robotGeometries();
        RobotData rd(model);
        forwardKinematics(model, rd, ArmVector::Zero(), qHand);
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
    }

    bool HandModel::openHandBlocked(const HandCloseOptions &options, HandCloseData &data, HandCloseResult &result) const
    {
        bool obstacle = false;
        if (linkBlocked(palmGeoms_, options, data, obstacle))
        {
            result.penetrating = true;
            result.reason = obstacle ? "open hand (palm) penetrates an obstacle" : "open hand (palm) penetrates the target";
            return true;
        }
        for (const std::vector<int> &geoms : fingerGeoms_)
            if (linkBlocked(geoms, options, data, obstacle))
            {
                result.penetrating = true;
                result.reason =
                    obstacle ? "open hand (finger) penetrates an obstacle" : "open hand (finger) penetrates the target";
                return true;
            }
        return false;
    }

    void HandModel::collectContacts(const HandCloseOptions &options, HandCloseData &data, HandCloseResult &result) const
    {
        for (int l : description().contactLinkIds)
            addContact(l, linkGeoms_[static_cast<std::size_t>(l)], options, data, result.contacts);
    }

    bool HandModel::linkBlocked(const std::vector<int> &geoms, const HandCloseOptions &options,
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

    bool HandModel::addContact(int link, const std::vector<int> &geoms, const HandCloseOptions &options,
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

    Eigen::MatrixXd HandModel::contactJacobian(const std::vector<Contact> &contacts, ContactModel model,
                                               const HandCloseData &data) const
    {
        const RobotModel &robot = *scene_->robot();
        const auto &fingers = description().fingers;
        const int rows = model == ContactModel::SoftFinger ? 4 : 3;
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows * static_cast<int>(contacts.size()), motorCount());
        const auto &X = data.collision.robot.X_WL;
        for (std::size_t i = 0; i < contacts.size(); ++i)
        {
            const Contact &c = contacts[i];
            const int f = fingerOfLink(c.link);
            if (f < 0)
                continue;
            const FingerDescription &fd = fingers[static_cast<std::size_t>(f)];
            // the finger's joints that move the contact link: those up to (and including) its parent chain
            Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
            for (std::size_t k = 0; k < fd.jointIds.size(); ++k)
            {
                bool moves = false;
                for (int l = c.link; l >= 0 && robot.links()[l].parentJoint >= 0;
                     l = robot.joints()[robot.links()[l].parentJoint].parentLink)
                    if (robot.links()[l].parentJoint == fd.jointIds[k])
                    {
                        moves = true;
                        break;
                    }
                if (!moves)
                    continue;
                const RobotJoint &j = robot.joints()[fd.jointIds[k]];
                const double rate = fd.coupling[k] * fd.closeDirection;
                const Eigen::Vector3d a = X[j.childLink].linear() * j.axis;
                if (j.type == JointType::Prismatic)
                    v += rate * a;
                else
                {
                    v += rate * a.cross(c.position - X[j.childLink].translation());
                    w += rate * a;
                }
            }
            const Eigen::Matrix3d R = contactFrame(c);
            const int col = motorOfFinger(f);
            J.block<3, 1>(rows * static_cast<int>(i), col) += R.transpose() * v;
            if (rows == 4)
                J(rows * static_cast<int>(i) + 3, col) += R.col(0).dot(w);
        }
        return J;
    }

    HandModelPtr createHandModel(CollisionScenePtr scene, int target, double opening)
    {
        if (!scene)
            throwError("createHandModel: null collision scene");
        if (!(opening >= 0.0) || !std::isfinite(opening))
            throwError("createHandModel: the finger opening must be finite and >= 0 (rad), got ", opening);
        switch (scene->robot()->hand().family)
        {
            case HandFamily::Barrett:
                return std::make_shared<BarrettHand>(std::move(scene), target, opening);
            case HandFamily::ParallelJaw:
                return std::make_shared<ParallelJawHand>(std::move(scene), target);
            case HandFamily::MultiFinger:
                return std::make_shared<MultiFingerHand>(std::move(scene), target);
        }
        throwError("createHandModel: unknown hand family");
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
        if (!std::isfinite(circleMinWidth) || circleMinWidth < 0.0)
            throwError("HandGeometry.circleMinWidth must be finite and >= 0 (m), got ", circleMinWidth);
        if (fingerLength < fingertipReach)
            throwError("HandGeometry.fingerLength must be >= fingertipReach (the palm is not past G), got ",
                       fingerLength, " < ", fingertipReach);
    }

}  // namespace ompl_grasp
