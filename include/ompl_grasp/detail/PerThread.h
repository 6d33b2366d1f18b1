/* ompl_grasp: one lazily created scratch object per thread, owned by its creator. */
#ifndef OMPL_GRASP_DETAIL_PER_THREAD_H
#define OMPL_GRASP_DETAIL_PER_THREAD_H

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace ompl_grasp
{
    namespace detail
    {
        inline std::uint64_t nextPerThreadId()
        {
            static std::atomic<std::uint64_t> counter{0};
            return ++counter;
        }

        /** \brief Per-thread scratch objects (e.g. CollisionData) for a const, thread-safe query object.

            local() returns this thread's object, creating it on first use (under a mutex, once per
            thread); later calls take a lock-free thread_local fast path. Objects are owned here and
            freed with this; ids are never reused, so a thread's cache can't alias a dead owner. */
        template <typename T>
        class PerThread
        {
        public:
            explicit PerThread(std::function<std::unique_ptr<T>()> factory)
              : id_(nextPerThreadId()), factory_(std::move(factory))
            {
            }
            PerThread(const PerThread &) = delete;
            PerThread &operator=(const PerThread &) = delete;

            T &local() const
            {
                thread_local std::uint64_t lastId = 0;
                thread_local T *lastItem = nullptr;
                if (lastId == id_)
                    return *lastItem;
                thread_local std::unordered_map<std::uint64_t, T *> cache;
                auto it = cache.find(id_);
                T *item;
                if (it != cache.end())
                    item = it->second;
                else
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    items_.push_back(factory_());
                    item = items_.back().get();
                    cache[id_] = item;
                }
                lastId = id_;
                lastItem = item;
                return *item;
            }

        private:
            std::uint64_t id_;
            std::function<std::unique_ptr<T>()> factory_;
            mutable std::mutex mutex_;
            mutable std::vector<std::unique_ptr<T>> items_;
        };
    }  // namespace detail
}  // namespace ompl_grasp

#endif
