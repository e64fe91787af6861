// An instance's worker outlives nothing: closing an instance waits for the call its worker is in, however long, rather
// than killing the thread (a thread killed inside the engine could leave its model lock held for every other instance).
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** A procedural stand-in whose call pays no heed to cancel for 1.5 s, as a model load does, and says when it is in a
    call and when that call has returned. */
class DeafGenerator : public ProceduralGenerator
{
public:
    DeafGenerator (std::shared_ptr<std::atomic<int>> in, std::shared_ptr<std::atomic<int>> out)
        : entered (std::move (in)), returned (std::move (out))
    {
    }
    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        ++*entered;
        juce::Thread::sleep (1500);
        auto m = ProceduralGenerator::extend (sofar, audio, targetFrames, settings, progress, cancel);
        ++*returned;
        return m;
    }

private:
    std::shared_ptr<std::atomic<int>> entered, returned;
};
} // namespace

TEST (Lifetime, ClosingAnInstanceWaitsForTheCallItsWorkerIsInEvenOneThatIgnoresCancel)
{
    auto entered = std::make_shared<std::atomic<int>> (0), returned = std::make_shared<std::atomic<int>> (0);
    FakePlayHead head;
    auto p =
        std::make_unique<IctusProcessor> (GeneratorFactory {}, std::make_unique<DeafGenerator> (entered, returned));
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    ASSERT_TRUE (play (*p, &head, 44100, 512, 0, 1.0, 440.0));
    ASSERT_TRUE (waitFor ([&] { return entered->load() > 0; }));
    p.reset(); // the host closes the instance mid-call
    EXPECT_EQ (returned->load(), entered->load()) << "every call the worker made has returned: none was abandoned";
}
