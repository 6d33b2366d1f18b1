/* ompl_grasp tests: contact sets shared by the grasp-quality test programs. */
#ifndef OMPL_GRASP_TESTS_VALIDITY_CONTACT_SETS_H
#define OMPL_GRASP_TESTS_VALIDITY_CONTACT_SETS_H

#include <cmath>
#include <vector>

#include "ompl_grasp/validity/grasp_quality.h"

namespace ompl_grasp_test
{
    /** Three fingertip contacts on a ball of radius 0.04 m centred at the origin, 120 deg apart, at latitude
        \a latitude (rad; > 0 above the equator); inward normals, mu 0.5. */
    inline std::vector<ompl_grasp::Contact> ballPinch(double latitude)
    {
        std::vector<ompl_grasp::Contact> cs;
        for (int k = 0; k < 3; ++k)
        {
            const double a = 2.0 * M_PI * k / 3.0;
            ompl_grasp::Contact c;
            c.position = 0.04 * Eigen::Vector3d(std::cos(latitude) * std::cos(a), std::cos(latitude) * std::sin(a),
                                                std::sin(latitude));
            c.normal = -c.position.normalized();
            c.mu = 0.5;
            cs.push_back(c);
        }
        return cs;
    }
}  // namespace ompl_grasp_test

#endif
