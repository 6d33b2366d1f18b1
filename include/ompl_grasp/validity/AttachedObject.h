/* ompl_grasp: a scene object held by the hand, checked against the scene while it is carried. */
#ifndef OMPL_GRASP_VALIDITY_ATTACHED_OBJECT_H
#define OMPL_GRASP_VALIDITY_ATTACHED_OBJECT_H

#include <vector>

#include <Eigen/Geometry>

#include "ompl_grasp/validity/CollisionScene.h"

namespace ompl_grasp
{
    /** \brief Distances (m) that decide, at the moment of attaching, what the held object may touch. */
    struct AttachOptions
    {
        /** \brief Robot geometries closer than this to the object when it is attached may touch it while it is
            carried (the hand links always may), like MoveIt's touch links (>= 0). */
        double touchDistance = 1e-3;
        /** \brief Scene objects closer than this to the object when it is attached are its supports (the table or
            the shelf board it stands on); attachedInCollision() skips them on request, for the first millimetres
            of the lift (>= 0). */
        double supportDistance = 2e-3;
        /** \brief Throws Error naming the field if a distance is negative or not finite. */
        void validate() const;
    };

    /** \brief A scene object rigidly fixed to a robot link (the grasped target after the hand closed), like MoveIt's
        attached collision objects: its geometry moves with the link and is checked against every other scene
        object (Ignored ones included: only the held object itself is skipped) and the robot geometries that did
        not touch it when it was attached. Immutable once made; share it between threads with their own
        CollisionData. */
    struct AttachedObject
    {
        int object = -1;                        ///< index into CollisionScene::objects()
        int link = -1;                          ///< robot link it is fixed to
        std::vector<int> geometries;            ///< its indices into CollisionScene::objectGeometries()
        std::vector<Eigen::Isometry3d> X_LS;    ///< pose of each of those geometries in the link frame
        std::vector<char> mayTouch;             ///< per robot geometry: 1 if it may touch the object
        std::vector<int> supports;              ///< objects within AttachOptions::supportDistance at attaching
        /** \brief How far (m, >= 0) the object reaches down into its supports at attaching (world z overlap of
            their bounding boxes; scenes may sink a can into its shelf board): it must rise this much plus the
            release height before the supports count. */
        double supportDepth = 0.0;
        Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();  ///< the link's world pose at attaching

        bool valid() const
        {
            return object >= 0 && link >= 0;
        }
        /** \brief World pose of geometry k (of geometries) when the link is at \a X_WL_now. */
        Eigen::Isometry3d geometryPose(std::size_t k, const Eigen::Isometry3d &X_WL_now) const
        {
            return X_WL_now * X_LS[k];
        }
    };

    /** \brief Attach scene object \a object to robot \a link with the robot at (qArm, qHand) (placed into \a data).
        Throws Error for an unknown object or link, a size mismatch, or bad options. */
    AttachedObject attachObject(const CollisionScene &scene, CollisionData &data, int object, int link,
                                const ArmVector &qArm, const Eigen::VectorXd &qHand, const AttachOptions &options = {});
    /** \brief The same into \a out, reusing its vectors' capacity (no allocation once warmed up). */
    void attachObject(const CollisionScene &scene, CollisionData &data, int object, int link, const ArmVector &qArm,
                      const Eigen::VectorXd &qHand, const AttachOptions &options, AttachedObject &out);

    /** \brief Whether the held object, with the robot as the last updateRobotGeometry() placed it in \a data,
        collides with a scene object (its supports only when \a checkSupports) or a robot geometry that may not
        touch it. Fills \a report (heldObject set, linkA the robot link or object the other scene object). */
    bool attachedInCollisionPlaced(const CollisionScene &scene, CollisionData &data, const AttachedObject &held,
                                   bool checkSupports, CollisionReport *report = nullptr);

    /** \brief The robot at (qArm, qHand) or the held object collides (robot: inCollision() on \a scene, in which the
        held object should be Ignored). */
    bool inCollisionHolding(const CollisionScene &scene, CollisionData &data, const AttachedObject &held,
                            const ArmVector &qArm, const Eigen::VectorXd &qHand, bool checkSupports,
                            CollisionReport *report = nullptr);
}  // namespace ompl_grasp

#endif
