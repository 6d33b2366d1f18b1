/* ompl_grasp: small helpers shared by the benchmark programs (bench/). */
#ifndef OMPL_GRASP_BENCH_BENCH_UTIL_H
#define OMPL_GRASP_BENCH_BENCH_UTIL_H

#include <ctime>
#include <sstream>
#include <string>
#include <vector>

namespace ompl_grasp_bench
{
    /** CPU time (s) of the calling thread: what a measurement costs, whatever else the machine runs. */
    inline double threadCpuSeconds()
    {
        timespec ts;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    }

    /** The non-empty items of a comma-separated list ("a,b,,c" -> a, b, c). */
    inline std::vector<std::string> splitList(const std::string &s)
    {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string item;
        while (std::getline(ss, item, ','))
            if (!item.empty())
                out.push_back(item);
        return out;
    }
}  // namespace ompl_grasp_bench

#endif
