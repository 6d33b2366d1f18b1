/* Shared helpers for the ompl_grasp tests. */
#ifndef OMPL_GRASP_TESTS_TEST_COMMON_H
#define OMPL_GRASP_TESTS_TEST_COMMON_H

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace ompl_grasp_test
{
    inline std::string sourcePath(const std::string &relative)
    {
        return std::string(OMPL_GRASP_SOURCE_DIR) + "/" + relative;
    }
    inline std::string robotUrdf()
    {
        return sourcePath("robots/wam7_bh280.urdf");
    }
    inline std::string readFile(const std::string &path)
    {
        std::ifstream in(path);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
}  // namespace ompl_grasp_test

/** Expects `statement` to throw ompl_grasp::Error whose message matches the regex `pattern`. */
#define EXPECT_ERROR_MATCHES(statement, pattern)                                                   \
    do                                                                                              \
    {                                                                                               \
        bool thrown_ = false;                                                                       \
        try                                                                                         \
        {                                                                                           \
            statement;                                                                              \
        }                                                                                           \
        catch (const ompl_grasp::Error &e_)                                                         \
        {                                                                                           \
            thrown_ = true;                                                                         \
            EXPECT_TRUE(std::regex_search(std::string(e_.what()), std::regex(pattern)))             \
                << "message: " << e_.what() << "\n pattern: " << (pattern);                        \
        }                                                                                           \
        EXPECT_TRUE(thrown_) << "expected ompl_grasp::Error from " #statement;                      \
    } while (0)

#endif
