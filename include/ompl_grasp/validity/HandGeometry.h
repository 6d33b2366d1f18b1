/* ompl_grasp: the dimensions of the open BarrettHand that approach rules and the slide scale with. */
#ifndef OMPL_GRASP_VALIDITY_HAND_GEOMETRY_H
#define OMPL_GRASP_VALIDITY_HAND_GEOMETRY_H

namespace ompl_grasp
{
    /** \brief Dimensions of the open hand in its grasp frame G (m; G z = approach, G x = the direction F1/F2 close
        toward F3 at spread 0). BarrettHand::openGeometry() measures them from the robot model's collision geometry
        (conservatively: from the links' bounding boxes); the defaults are that measurement for the bundled
        robots/wam7_bh280.urdf (fingers straight at proximal 0, docs/ROBOT.md). */
    struct HandGeometry
    {
        /** \brief Gap across G x between the inner faces of F3 and of the F1/F2 pair with the open two-opposing-one
            preshape (spread 0): the widest object the open fingers can straddle (> 0). */
        double aperture = 0.081;
        /** \brief Diameter of the largest cylinder, coaxial with G z and centred on the circle through the three
            knuckles, that the open circle preshape's fingers surround (spread::circle; >= 0, 0: none). */
        double circleAperture = 0.1112;
        /** \brief Narrowest object (m, >= 0) the circle preshape closes on head-on: twice the largest distance from
            the knuckle circle's centre to a finger's closing plane (the BH8-280's F1 and F2 close in planes 28.6 mm
            off it; a thinner object meets them only with the edges of their links). */
        double circleMinWidth = 0.0572;
        /** \brief Distance along G z from G to the tips of the open fingers (> 0 past G). */
        double fingertipReach = 0.075;
        /** \brief Distance along G z from the palm surface to the tips of the open fingers (> 0). */
        double fingerLength = 0.115;
        /** \brief Half of the extent along G y of the open F1/F2 pair at spread 0 (> 0): the band of an object the
            pair's two fingers cover. */
        double pairHalfWidth = 0.0355;

        /** \brief Throws ompl_grasp::Error naming the field ("HandGeometry.aperture ...") when a value is not finite
            and > 0 (circleAperture, circleMinWidth: >= 0), or fingerLength < fingertipReach. */
        void validate() const;
    };
}  // namespace ompl_grasp

#endif
