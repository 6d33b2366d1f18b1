/* ompl_grasp: BarrettHand BH8-280 closing simulation (TorqueSwitch breakaway) and contacts. */
#ifndef OMPL_GRASP_VALIDITY_BARRETT_HAND_H
#define OMPL_GRASP_VALIDITY_BARRETT_HAND_H

#include <array>
#include <string>
#include <vector>

#include "ompl_grasp/validity/HandModel.h"

namespace ompl_grasp
{
    /** \brief The BH8-280 closing model (HandFamily::Barrett) on a CollisionScene. Joint and link roles come from
        the robot's HandDescription (fingers F1, F2, F3 as [proximal, distal] chains, the spread joint; the built-in
        description names bh_j11, bh_j12/bh_j13, ...; palm bh_palm), throwing Error when the model lacks them.

        close(): set the preshape (spread, fingers open), check the open hand, then step every moving finger
        toward closed. A proximal link that would penetrate the target or an obstacle stops (its angle
        refined by bisection) and its distal keeps closing (breakaway); a distal link that is blocked stops
        its whole finger; a finger at its joint limit stops. Contacts are the hand links (palm included)
        within contactDistance of the target: the nearest point on the target surface, its inward normal
        and the link index. Allocation-free after the first call per thread, except for the contacts of
        the result. */
    class BarrettHand : public HandModel
    {
    public:
        /** \param target index of the grasped object in scene->objects().
            \param opening how far (rad) every preshape opens the proximal joints beyond the travel hand (clamped to
            [0, HandDescription::maxOpening]; the distal joints follow at their coupling ratio). */
        BarrettHand(CollisionScenePtr scene, int target, double opening = 0.0);

        /** \brief Hand vector of the open hand at \a spread (rad, clamped into the spread joint's limits), the
            fingers opened by opening(). */
        Eigen::VectorXd preshape(double spread) const override;

        /** \brief The open hand at spread 0 without the opening (RobotModel::openHand() with the spread at 0). */
        Eigen::VectorXd travelHand() const override;

        double opening() const override
        {
            return opening_;
        }

        bool close(const ArmVector &qArm, double spread, const HandCloseOptions &options, HandCloseData &data,
                   HandCloseResult &result) const override;

        /** \brief Knuckles (origins of the proximal flexion joints) of F1, F2, F3 in the grasp frame G (m) with the
            open hand at \a spread (rad, clamped like preshape()). Pure kinematics (allocates; not for hot paths). */
        std::array<Eigen::Vector3d, 3> knuckles_G(double spread) const;

        /** \brief The open hand's dimensions (HandGeometry): the corners of the finger and palm links' bounding boxes
            in G with the fingers open (by opening()) at spread 0, and at \a circleSpread (rad) for
            HandGeometry::circleAperture and circleMinWidth (from the fingers' flexion axes). The aperture is the gap between the distal links of F3 and of F1/F2 (with
            straight fingers the gap of the whole fingers; opened fingers diverge, so it is the gap at the distal
            joints, where an object wider than the knuckles' gap meets them). Throws Error when the fingers do not
            straddle the palm axis at spread 0. */
        HandGeometry openGeometry(double circleSpread = 1.0471975511965976) const override;

        /** \brief The circumcentre of the knuckles at \a spread (in G, z = 0). */
        Eigen::Vector3d preshapeCentre_G(double spread) const override;

        int motorCount() const override
        {
            return 3;
        }

    protected:
        int motorOfFinger(int f) const override
        {
            return f;
        }

    private:
        struct Finger
        {
            int proximalJoint = -1, distalJoint = -1;  ///< joint indices (model)
            int proximalIndex = -1, distalIndex = -1;  ///< hand-vector indices
            int proximalLink = -1, distalLink = -1;
            std::vector<int> proximalGeoms, distalGeoms;  ///< robot geometry indices (with links fixed to them)
            double distalRatio = 1.0 / 3.0;               ///< distal rate per proximal rate before breakaway
        };

        /** The open hand at \a spread with the fingers opened by \a opening (rad). */
        Eigen::VectorXd openHand(double spread, double opening) const;
        void placeFinger(const Finger &f, const Eigen::VectorXd &qHand, HandCloseData &data) const;
        void placeGeoms(const std::vector<int> &geoms, CollisionData &data) const;

        int spreadIndex_ = -1;
        std::array<Finger, 3> fingers_;
        double opening_ = 0.0;
    };
}  // namespace ompl_grasp

#endif
