/* ompl_grasp: the project's one error type. */
#ifndef OMPL_GRASP_ERROR_H
#define OMPL_GRASP_ERROR_H

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace ompl_grasp
{
    /** \brief The one exception type ompl_grasp throws for bad input and misconfiguration
        (malformed URDF/YAML, unknown ids, wrong sizes, NaN, non-positive dimensions).

        Messages name the file and the field where there is one, e.g.
        "scenes/table.yaml: world.collision_objects[2].primitives[0].dimensions: expected 3 values, got 2".
        Expected outcomes (IK failure, no grasp found, planner timeout) are reported as status
        values, never as exceptions. */
    class Error : public std::invalid_argument
    {
    public:
        explicit Error(const std::string &what) : std::invalid_argument(what)
        {
        }
    };

    namespace detail
    {
        inline void appendAll(std::ostringstream &)
        {
        }
        template <typename T, typename... Rest>
        void appendAll(std::ostringstream &os, T &&first, Rest &&...rest)
        {
            os << std::forward<T>(first);
            appendAll(os, std::forward<Rest>(rest)...);
        }
    }  // namespace detail

    /** \brief Throw ompl_grasp::Error with the concatenation of \a parts (anything streamable). */
    template <typename... Parts>
    [[noreturn]] void throwError(Parts &&...parts)
    {
        std::ostringstream os;
        os.precision(17);
        detail::appendAll(os, std::forward<Parts>(parts)...);
        throw Error(os.str());
    }
}  // namespace ompl_grasp

#endif
