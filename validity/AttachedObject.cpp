#include "ompl_grasp/validity/AttachedObject.h"

#include <algorithm>
#include <cmath>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    void AttachOptions::validate() const
    {
        if (!(touchDistance >= 0.0) || !std::isfinite(touchDistance))
            throwError("AttachOptions.touchDistance must be finite and >= 0 (m), got ", touchDistance);
        if (!(supportDistance >= 0.0) || !std::isfinite(supportDistance))
            throwError("AttachOptions.supportDistance must be finite and >= 0 (m), got ", supportDistance);
    }

    namespace
    {
        double pairDistance(const fcl::CollisionGeometry<double> *a, const Eigen::Isometry3d &Xa,
                            const fcl::CollisionGeometry<double> *b, const Eigen::Isometry3d &Xb, CollisionData &data)
        {
            data.distanceResult.clear();
            return fcl::distance(a, Xa, b, Xb, data.distanceRequest, data.distanceResult);
        }

        bool pairCollides(const fcl::CollisionGeometry<double> *a, const Eigen::Isometry3d &Xa,
                          const fcl::CollisionGeometry<double> *b, const Eigen::Isometry3d &Xb, CollisionData &data)
        {
            data.result.clear();
            fcl::collide(a, Xa, b, Xb, data.request, data.result);
            return data.result.isCollision();
        }
    }  // namespace

    AttachedObject attachObject(const CollisionScene &scene, CollisionData &data, int object, int link,
                                const ArmVector &qArm, const Eigen::VectorXd &qHand, const AttachOptions &options)
    {
        AttachedObject held;
        attachObject(scene, data, object, link, qArm, qHand, options, held);
        return held;
    }

    void attachObject(const CollisionScene &scene, CollisionData &data, int object, int link, const ArmVector &qArm,
                      const Eigen::VectorXd &qHand, const AttachOptions &options, AttachedObject &held)
    {
        options.validate();
        if (object < 0 || object >= static_cast<int>(scene.objects().size()))
            throwError("attachObject: object index ", object, " not in [0, ", scene.objects().size(), ")");
        const RobotModel &model = *scene.robot();
        if (link < 0 || link >= static_cast<int>(model.links().size()))
            throwError("attachObject: link index ", link, " not in [0, ", model.links().size(), ")");
        // a held object is carried as its collision geometries (primitives and meshes); planes cannot be carried
        if (!scene.objects()[object].planes.empty())
            throwError("attachObject: object '", scene.objects()[object].id, "' is a plane: it cannot be held");
        if (qHand.size() != model.handDof())
            throwError("attachObject: hand vector has ", qHand.size(), " values, the model ", model.handDof());
        updateRobotGeometry(scene, data, qArm, qHand);
        held.object = object;
        held.link = link;
        held.X_WL = data.robot.X_WL[link];
        held.geometries.clear();
        held.X_LS.clear();
        held.supports.clear();
        held.supportDepth = 0.0;
        const auto &objs = scene.objectGeometries();
        for (std::size_t k = 0; k < objs.size(); ++k)
            if (objs[k].object == object)
            {
                held.geometries.push_back(static_cast<int>(k));
                held.X_LS.push_back(held.X_WL.inverse() * objs[k].X_WS);
            }
        // distances only for pairs whose oriented boxes, grown by the distance, overlap
        const Eigen::Vector3d touch = Eigen::Vector3d::Constant(options.touchDistance + 1e-9);
        const Eigen::Vector3d support = Eigen::Vector3d::Constant(options.supportDistance + 1e-9);
        const auto &geoms = scene.robotGeometries();
        held.mayTouch.assign(geoms.size(), 0);
        for (std::size_t g = 0; g < geoms.size(); ++g)
        {
            if (geoms[g].isHand)
            {
                held.mayTouch[g] = 1;
                continue;
            }
            for (int k : held.geometries)
                if (orientedBoxesOverlap(data.X_WG[g], geoms[g].halfExtents + touch, objs[k].X_WS, objs[k].halfExtents) &&
                    pairDistance(geoms[g].geometry.get(), data.X_WG[g], objs[k].geometry.get(), objs[k].X_WS, data) <=
                        options.touchDistance)
                    held.mayTouch[g] = 1;
        }
        for (std::size_t m = 0; m < objs.size(); ++m)
        {
            const int o = objs[m].object;
            if (o == object || std::find(held.supports.begin(), held.supports.end(), o) != held.supports.end())
                continue;
            for (int k : held.geometries)
                if (orientedBoxesOverlap(objs[k].X_WS, objs[k].halfExtents + support, objs[m].X_WS, objs[m].halfExtents) &&
                    pairDistance(objs[k].geometry.get(), objs[k].X_WS, objs[m].geometry.get(), objs[m].X_WS, data) <=
                        options.supportDistance)
                {
                    held.supports.push_back(o);
                    break;
                }
        }
        held.supportDepth = 0.0;
        for (const ObjectGeometry &og : objs)
        {
            if (std::find(held.supports.begin(), held.supports.end(), og.object) == held.supports.end())
                continue;
            for (int k : held.geometries)
                held.supportDepth = std::max(held.supportDepth, og.aabb.max_.z() - objs[k].aabb.min_.z());
        }
    }

    bool attachedInCollisionPlaced(const CollisionScene &scene, CollisionData &data, const AttachedObject &held,
                                   bool checkSupports, CollisionReport *report)
    {
        const auto &objs = scene.objectGeometries();
        const auto &geoms = scene.robotGeometries();
        const Eigen::Isometry3d &X_WL = data.robot.X_WL[held.link];
        for (std::size_t k = 0; k < held.geometries.size(); ++k)
        {
            const ObjectGeometry &hg = objs[held.geometries[k]];
            const Eigen::Isometry3d X = held.geometryPose(k, X_WL);
            for (const ObjectGeometry &og : objs)
            {
                if (og.object == held.object)
                    continue;
                if (!checkSupports)
                {
                    bool support = false;
                    for (int s : held.supports)
                        support = support || s == og.object;
                    if (support)
                        continue;
                }
                if (!orientedBoxesOverlap(X, hg.halfExtents, og.X_WS, og.halfExtents))
                    continue;
                if (pairCollides(hg.geometry.get(), X, og.geometry.get(), og.X_WS, data))
                {
                    if (report)
                    {
                        *report = CollisionReport();
                        report->collision = true;
                        report->heldObject = held.object;
                        report->object = og.object;
                    }
                    return true;
                }
            }
            for (std::size_t g = 0; g < geoms.size(); ++g)
            {
                if (held.mayTouch[g] || !orientedBoxesOverlap(X, hg.halfExtents, data.X_WG[g], geoms[g].halfExtents))
                    continue;
                if (pairCollides(hg.geometry.get(), X, geoms[g].geometry.get(), data.X_WG[g], data))
                {
                    if (report)
                    {
                        *report = CollisionReport();
                        report->collision = true;
                        report->heldObject = held.object;
                        report->linkA = geoms[g].link;
                    }
                    return true;
                }
            }
        }
        return false;
    }

    bool inCollisionHolding(const CollisionScene &scene, CollisionData &data, const AttachedObject &held,
                            const ArmVector &qArm, const Eigen::VectorXd &qHand, bool checkSupports,
                            CollisionReport *report)
    {
        if (inCollision(scene, data, qArm, qHand, report))
            return true;
        return attachedInCollisionPlaced(scene, data, held, checkSupports, report);
    }
}  // namespace ompl_grasp
