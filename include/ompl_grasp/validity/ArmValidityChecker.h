/* ompl_grasp: OMPL state validity checker for the arm in a CollisionScene. */
#ifndef OMPL_GRASP_VALIDITY_ARM_VALIDITY_CHECKER_H
#define OMPL_GRASP_VALIDITY_ARM_VALIDITY_CHECKER_H

#include <ompl/base/StateValidityChecker.h>
#include <ompl/util/ClassForward.h>

#include "ompl_grasp/detail/PerThread.h"
#include "ompl_grasp/validity/CollisionScene.h"

namespace ompl_grasp
{
    OMPL_CLASS_FORWARD(ArmValidityChecker);

    /** \brief A state (arm vector of an ArmStateSpace) is valid when it is finite, inside the joint
        limits and the robot, with the hand at the checker's hand configuration, collides neither
        with an obstacle nor with itself.

        Thread-safe: isValid() keeps no shared mutable state; each thread gets its own CollisionData
        (created on its first call). clearance() is FCL's minimum distance to the obstacles (m). */
    class ArmValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        /** \param qHand hand vector used for every check (default: the model's open hand). */
        ArmValidityChecker(const ompl::base::SpaceInformationPtr &si, CollisionScenePtr scene,
                           const Eigen::VectorXd &qHand = Eigen::VectorXd());

        bool isValid(const ompl::base::State *state) const override;
        bool isValid(const ompl::base::State *state, double &dist) const override;
        double clearance(const ompl::base::State *state) const override;

        /** \brief Check an arm vector directly; fills \a report when given. */
        bool isValid(const ArmVector &q, CollisionReport *report = nullptr) const;

        const CollisionScenePtr &scene() const
        {
            return scene_;
        }
        const Eigen::VectorXd &handConfiguration() const
        {
            return qHand_;
        }
        /** \brief Not thread-safe: call before planning. Throws Error on a wrong size. Clears the variants. */
        void setHandConfiguration(const Eigen::VectorXd &qHand);

        /** \brief Further hand vectors a state must also be valid with (e.g. the other preshapes a grasp may
            use: the hand keeps its preshape along the whole path). Checked after the main configuration, hand
            links only. Not thread-safe: call before planning. */
        void setHandVariants(const std::vector<Eigen::VectorXd> &variants);
        const std::vector<Eigen::VectorXd> &handVariants() const
        {
            return variants_;
        }

    private:
        CollisionScenePtr scene_;
        Eigen::VectorXd qHand_;
        std::vector<Eigen::VectorXd> variants_;
        detail::PerThread<CollisionData> data_;
    };
}  // namespace ompl_grasp

#endif
