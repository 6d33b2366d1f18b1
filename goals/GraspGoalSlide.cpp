/* ompl_grasp: GraspGoalRegion's open-hand slide toward the object (the hand placed at a candidate pose, moved along
   its approach axis until first contact) and the pre-grasp pose. Split from GraspGoalRegion.cpp. */
#include "ompl_grasp/goals/GraspGoalRegion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/detail/Broadphase.h"

namespace ompl_grasp
{
    void GraspGoalRegion::prepareHand(ThreadData &td, double spread) const
    {
        if (td.cachedSpread == spread)
            return;
        const RobotModel &model = *scene_->robot();
        forwardKinematics(model, td.robot, ArmVector::Zero(), checker_->hand().preshape(spread));
        const Eigen::Isometry3d X_GW = td.robot.X_WL[model.graspFrame()].inverse();
        for (std::size_t l = 0; l < model.links().size(); ++l)
            td.X_GL[l] = X_GW * td.robot.X_WL[l];
        td.cachedSpread = spread;
    }

    bool GraspGoalRegion::handBlocked(ThreadData &td, const Eigen::Isometry3d &X_WG, bool &hitsTarget) const
    {
        return slideStepBlocked(td, X_WG, -1.0, hitsTarget);
    }

    bool GraspGoalRegion::handTouchesTarget(ThreadData &td, const Eigen::Isometry3d &X_WG,
                                            const std::vector<Eigen::Isometry3d> &X_GL) const
    {
        const auto &rg = scene_->robotGeometries();
        const auto &og = scene_->objectGeometries();
        CollisionData &cd = td.collision;
        for (int g : handGeoms_)
        {
            const Eigen::Isometry3d X = X_WG * X_GL[rg[g].link] * rg[g].X_LS;
            for (const ObjectGeometry &o : og)
            {
                if (o.object != targetIndex_ || !detail::sphereOverlapsBox(X.translation(), rg[g].radius, o.aabb))
                    continue;
                cd.result.clear();
                fcl::collide(rg[g].geometry.get(), X, o.geometry.get(), o.X_WS, cd.request, cd.result);
                if (cd.result.isCollision())
                    return true;
            }
        }
        return false;
    }

    bool GraspGoalRegion::planningHandClear(ThreadData &td, const Eigen::Isometry3d &X_WG) const
    {
        const auto *avc = dynamic_cast<const ArmValidityChecker *>(si_->getStateValidityChecker().get());
        if (!avc || avc->handConfiguration().size() == 0)
            return true;
        const Eigen::VectorXd &qHand = avc->handConfiguration();
        if (td.cachedPlanHand.size() != qHand.size() || td.cachedPlanHand != qHand)
        {
            const RobotModel &model = *scene_->robot();
            forwardKinematics(model, td.robot, ArmVector::Zero(), qHand);
            const Eigen::Isometry3d X_GW = td.robot.X_WL[model.graspFrame()].inverse();
            td.X_GL_plan.resize(model.links().size());
            for (std::size_t l = 0; l < model.links().size(); ++l)
                td.X_GL_plan[l] = X_GW * td.robot.X_WL[l];
            td.cachedPlanHand = qHand;
        }
        return !handTouchesTarget(td, X_WG, td.X_GL_plan);
    }

    namespace
    {
        /** Distance (m, >= 0; infinity if never) the centre \a c can travel along the unit \a z before it enters
            \a box inflated by \a r on every side (a superset of where a sphere of radius r overlaps the box). */
        double entryDistance(const Eigen::Vector3d &c, const Eigen::Vector3d &z, double r, const fcl::AABB<double> &box)
        {
            double enter = 0.0, leave = std::numeric_limits<double>::infinity();
            for (int i = 0; i < 3; ++i)
            {
                const double lo = box.min_[i] - r, hi = box.max_[i] + r;
                if (std::abs(z[i]) < 1e-12)
                {
                    if (c[i] < lo || c[i] > hi)
                        return std::numeric_limits<double>::infinity();
                    continue;
                }
                double t0 = (lo - c[i]) / z[i], t1 = (hi - c[i]) / z[i];
                if (t0 > t1)
                    std::swap(t0, t1);
                enter = std::max(enter, t0);
                leave = std::min(leave, t1);
            }
            return enter > leave ? std::numeric_limits<double>::infinity() : enter;
        }
    }  // namespace

    bool GraspGoalRegion::slideStepBlocked(ThreadData &td, const Eigen::Isometry3d &X_WG, double s,
                                           bool &hitsTarget) const
    {
        // The open hand at X_WG against the obstacles (true: blocked) and the target (hitsTarget). With s >= 0
        // (slide position, m) the (hand geometry, object) pairs proven apart there are skipped: the slide is a
        // pure translation along z, so a pair at distance d stays apart for the next d metres, and each skipped
        // pair would have tested free, so the outcome is the same as with every pair tested (s < 0: handBlocked).
        const bool skip = s >= 0.0;
        const auto &rg = scene_->robotGeometries();
        const auto &og = scene_->objectGeometries();
        CollisionData &cd = td.collision;
        const Eigen::Vector3d z = X_WG.linear().col(2);
        const double margin = 1e-6;  // m, against rounding in the bounds
        hitsTarget = false;
        bool obstacle = false;
        for (std::size_t gi = 0; gi < handGeoms_.size(); ++gi)
        {
            const int g = handGeoms_[gi];
            const Eigen::Isometry3d X = X_WG * td.X_GL[rg[g].link] * rg[g].X_LS;
            for (std::size_t oi = 0; oi < og.size(); ++oi)
            {
                const ObjectGeometry &o = og[oi];
                const ObjectMode mode = scene_->objectMode(o.object);
                const bool isTarget = o.object == targetIndex_;
                if (!isTarget && mode != ObjectMode::Obstacle)
                    continue;
                if (isTarget && hitsTarget)
                    continue;
                double unused = 0.0;
                double &freeUntil = skip ? td.slideFreeUntil[gi * og.size() + oi] : unused;
                if (skip && s < freeUntil)
                    continue;
                if (!detail::sphereOverlapsBox(X.translation(), rg[g].radius, o.aabb))
                {
                    if (skip)
                        freeUntil = s + entryDistance(X.translation(), z, rg[g].radius, o.aabb) - margin;
                    continue;
                }
                if (skip && isTarget)
                {
                    // the target's distance bound (GraspTarget::distanceLowerBound) bounds the distance to its
                    // collision geometry from below; taken at the cover spheres, tighter than the bounding sphere
                    // for the long links
                    double clear = std::numeric_limits<double>::infinity();
                    for (const Eigen::Vector3d &c : rg[g].coverCentres)
                        clear = std::min(clear, graspTarget_->distanceLowerBound(X * c) - rg[g].coverRadius);
                    if (clear > margin)
                    {
                        freeUntil = s + clear - margin;
                        continue;
                    }
                }
                cd.result.clear();
                fcl::collide(rg[g].geometry.get(), X, o.geometry.get(), o.X_WS, cd.request, cd.result);
                if (cd.result.isCollision())
                {
                    if (isTarget)
                        hitsTarget = true;
                    else
                        obstacle = true;
                }
            }
            if (obstacle)
                return true;
        }
        return false;
    }

    bool GraspGoalRegion::slideToContact(const Eigen::Isometry3d &X_WG0, double spread, Eigen::Isometry3d &X_WG,
                                         bool standoffClear) const
    {
        ThreadData &td = data_.local();
        prepareHand(td, spread);
        const Eigen::Vector3d z = X_WG0.linear().col(2);
        const double maxTravel = slideTravel();
        bool touching = false;
        auto at = [&](double s) {
            Eigen::Isometry3d X = X_WG0;
            X.translation() += s * z;
            return X;
        };
        if (!standoffClear && (handBlocked(td, at(0.0), touching) || touching))
            return false;  // blocked or already touching at the stand-off
        double free = 0.0, hit = -1.0;
        td.slideFreeUntil.assign(handGeoms_.size() * scene_->objectGeometries().size(), 0.0);
        for (double s = options_.slideStep; s <= maxTravel; s += options_.slideStep)
        {
            const bool blocked = options_.slideSkipsClearPairs ? slideStepBlocked(td, at(s), s, touching)
                                                               : handBlocked(td, at(s), touching);
            if (blocked)
            {
                // an obstacle before the target: the end of the slide only if the open fingers reach around it, the
                // grasp frame near its surface or the fingertips past its centre (they close under the widest
                // section of an object lower than the fingers)
                const Eigen::Vector3d p = at(free).translation();
                const Eigen::Vector3d tips = p + options_.approach.hand->fingertipReach * z;
                if (!(options_.obstacleStopDistance >= 0.0) ||
                    (graspTarget_->distanceLowerBound(p) > options_.obstacleStopDistance &&
                     (tips - graspTarget_->centerOfMass()).dot(z) < 0.0))
                    return false;
                hit = s;
                break;
            }
            if (touching)
            {
                hit = s;
                break;
            }
            free = s;
        }
        if (hit < 0.0)
            return false;
        while (hit - free > 2e-4)
        {
            const double mid = 0.5 * (free + hit);
            const bool blocked = handBlocked(td, at(mid), touching);
            if (blocked || touching)
                hit = mid;
            else
                free = mid;
        }
        X_WG = at(std::max(0.0, free - options_.contactGap));
        return true;
    }

    double GraspGoalRegion::slideTravel() const
    {
        return options_.approach.standoff + 2.0 * graspTarget_->boundingRadius() + 0.05;
    }

    Eigen::Isometry3d GraspGoalRegion::preGraspPose(const Eigen::Isometry3d &X_WG) const
    {
        const Eigen::Vector3d z = X_WG.linear().col(2);
        double back = options_.approach.standoff;
        // opened fingers (a wide target): the arm arrives with the straight ones, which reach where the object is,
        // so the pre-grasp also backs off by the depth of G inside the object along -z (bisection on the distance
        // bound, which errs outward)
        const Eigen::Vector3d p = X_WG.translation();
        if (checker_->hand().opening() > 0.0 && graspTarget_->distanceLowerBound(p) < 0.0)
        {
            double lo = 0.0, hi = 2.0 * graspTarget_->boundingRadius() + 0.01;
            for (int k = 0; k < 30; ++k)
            {
                const double mid = 0.5 * (lo + hi);
                (graspTarget_->distanceLowerBound(p - mid * z) < 0.0 ? lo : hi) = mid;
            }
            back += hi;
        }
        Eigen::Isometry3d X = X_WG;
        X.translation() -= back * z;
        return X;
    }
}  // namespace ompl_grasp
