/* ompl_grasp: wall-clock helpers for the timing breakdowns (internal). */
#ifndef OMPL_GRASP_DETAIL_TIMING_H
#define OMPL_GRASP_DETAIL_TIMING_H

#include <chrono>

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief Seconds elapsed since \a t0 (steady clock). */
        inline double secondsSince(std::chrono::steady_clock::time_point t0)
        {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
    }  // namespace detail
}  // namespace ompl_grasp

#endif
