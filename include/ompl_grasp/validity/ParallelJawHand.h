/* ompl_grasp: parallel-jaw gripper closing model (two fingers closing toward each other). */
#ifndef OMPL_GRASP_VALIDITY_PARALLEL_JAW_HAND_H
#define OMPL_GRASP_VALIDITY_PARALLEL_JAW_HAND_H

#include "ompl_grasp/validity/HandModel.h"

namespace ompl_grasp
{
    /** \brief HandFamily::ParallelJaw: two fingers, each on one movable joint (prismatic, e.g. the Franka Hand, or
        revolute), opening along the grasp frame's x axis on either side of its origin.

        close(): open both fingers (the limit opposite to each finger's close_direction), check the open hand, then
        step both fingers toward closed together; a finger that would penetrate the target or an obstacle stops
        (refined by bisection) while the other goes on, as a gripper whose fingers share one motor through a
        differential or whose arm complies sideways (the object is not pushed). Contacts are the contact links
        within contactDistance of the target. One motor drives both fingers (contactJacobian has one column).
        Steps: HandCloseOptions::step (rad) for revolute fingers, kPrismaticStep for prismatic ones; refinement to
        refineTolerance (rad) or kPrismaticTolerance. */
    class ParallelJawHand : public HandModel
    {
    public:
        static constexpr double kPrismaticStep = 0.002;       ///< m per closing step
        static constexpr double kPrismaticTolerance = 1e-4;  ///< m, bisection resolution of a stopped finger

        ParallelJawHand(CollisionScenePtr scene, int target);

        /** \brief The open hand (no preshape degrees of freedom: \a spread is ignored). */
        Eigen::VectorXd preshape(double spread) const override;

        bool close(const ArmVector &qArm, double spread, const HandCloseOptions &options, HandCloseData &data,
                   HandCloseResult &result) const override;

        /** \brief aperture = the gap across G x between the open fingers' inner faces, fingertipReach and
            fingerLength along G z, pairHalfWidth = half the fingers' extent along G y, circleAperture 0 (no
            enveloping preshape). Throws Error when the open fingers are not on both sides of G's origin along x. */
        HandGeometry openGeometry(double circleSpread = 1.0471975511965976) const override;

        int motorCount() const override
        {
            return 1;
        }

    protected:
        int motorOfFinger(int) const override
        {
            return 0;
        }

    private:
        int jointIndex_[2] = {-1, -1};  ///< hand-vector index of each finger's joint
        int joint_[2] = {-1, -1};       ///< model joint index
    };
}  // namespace ompl_grasp

#endif
