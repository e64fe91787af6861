#include "distributed/World.h"
#include "ictus/Error.h"

#include <nlohmann/json.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>

namespace ictus::cli
{

namespace
{
int parseNumber (const std::string& text, const std::string& name, int low, int high)
{
    try
    {
        std::size_t used = 0;
        const long value = std::stol (text, &used);
        if (used == text.size() && value >= low && value <= high)
            return int (value);
    }
    catch (const std::exception&)
    {
    }
    throw Error (name + ": not a whole number in [" + std::to_string (low) + ", " + std::to_string (high) + "]: '"
                 + text + "'");
}

/** An environment variable's number, or fallback when it is unset or empty. */
int environmentNumber (const char* name, int fallback, int low, int high)
{
    const char* value = std::getenv (name);
    return value == nullptr || *value == '\0' ? fallback : parseNumber (value, name, low, high);
}

std::string environmentText (const char* name, const std::string& fallback)
{
    const char* value = std::getenv (name);
    return value == nullptr || *value == '\0' ? fallback : std::string (value);
}

/** The first line of what a c10d or Gloo error says (c10::Error appends a C++ backtrace). */
std::string firstLine (const std::string& text)
{
    const auto end = text.find ('\n');
    return end == std::string::npos ? text : text.substr (0, end);
}

/** What differs between two values: for JSON objects, each differing field with both values; else both whole. */
std::string differences (const std::string& mine, const std::string& theirs, int rank)
{
    const auto a = nlohmann::json::parse (mine, nullptr, false), b = nlohmann::json::parse (theirs, nullptr, false);
    const auto other = "rank " + std::to_string (rank) + " ";
    if (a.is_discarded() || b.is_discarded() || ! a.is_object() || ! b.is_object())
        return "rank 0 " + mine + ", " + other + theirs;
    std::string text;
    for (const auto& change : nlohmann::json::diff (a, b))
    {
        const nlohmann::json::json_pointer path (change.at ("path").get<std::string>());
        const auto field = path.to_string().substr (1);
        text += (text.empty() ? "" : "; ") + field + ": rank 0 " + (a.contains (path) ? a.at (path).dump() : "(none)")
                + ", " + other + (b.contains (path) ? b.at (path).dump() : "(none)");
    }
    return text;
}

std::string describe (const std::exception& e)
{
    if (const auto* c10 = dynamic_cast<const c10::Error*> (&e))
        return firstLine (c10->what_without_backtrace());
    return firstLine (e.what());
}
} // namespace

WorldOptions resolveWorld (const WorldFlags& flags)
{
    WorldOptions o;
    o.size = flags.size > 0 ? flags.size : environmentNumber ("WORLD_SIZE", 1, 1, 65536);
    o.rank = flags.rank >= 0 ? flags.rank : environmentNumber ("RANK", 0, 0, 65535);
    if (o.rank >= o.size)
        throw Error ("rank " + std::to_string (o.rank) + " is not below the world size " + std::to_string (o.size)
                     + " (--rank / RANK, --world-size / WORLD_SIZE)");
    const bool fromFlags = flags.rank >= 0 || flags.size > 0;
    o.localRank = fromFlags ? 0 : environmentNumber ("LOCAL_RANK", 0, 0, 65535);
    o.localSize = fromFlags ? 1 : environmentNumber ("LOCAL_WORLD_SIZE", 1, 1, 65536);
    o.masterAddress = environmentText ("MASTER_ADDR", o.masterAddress);
    o.masterPort = environmentNumber ("MASTER_PORT", o.masterPort, 1, 65535);
    if (! flags.master.empty())
    {
        const auto colon = flags.master.rfind (':');
        if (colon == std::string::npos || colon == 0)
            throw Error ("--master " + flags.master + ": expected ADDRESS:PORT, e.g. 10.0.0.1:29500");
        o.masterAddress = flags.master.substr (0, colon);
        o.masterPort = parseNumber (flags.master.substr (colon + 1), "--master's port", 1, 65535);
    }
    if (! (flags.timeoutSeconds > 0.0))
        throw Error ("--dist-timeout must be positive");
    o.timeoutSeconds = flags.timeoutSeconds;
    return o;
}

struct World::Group
{
    c10::intrusive_ptr<c10d::Store> store;
    c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
    int64_t keys = 0; ///< store keys used so far (each requireSame takes fresh ones)
};

namespace
{
/** Runs a c10d call, turning whatever it throws into one clear ictus::Error. */
void guarded (const World& world, const std::string& what, const std::function<void()>& call)
{
    try
    {
        call();
    }
    catch (const Error&)
    {
        throw;
    }
    catch (const std::exception& e)
    {
        throw Error (
            "distributed training, rank " + std::to_string (world.rank()) + " of " + std::to_string (world.size())
            + ": " + what + " failed (a process of the job stopped, the network failed or "
            + std::to_string (int (world.options().timeoutSeconds)) + " s passed; --dist-timeout): " + describe (e));
    }
}

std::chrono::milliseconds millisecondsOf (double seconds)
{
    return std::chrono::milliseconds (int64_t (seconds * 1000.0));
}

std::shared_ptr<::gloo::transport::Device> glooDevice (const WorldOptions& o)
{
    const auto interface = environmentText ("GLOO_SOCKET_IFNAME", "");
    if (! interface.empty())
        return c10d::ProcessGroupGloo::createDeviceForInterface (interface);
    if (o.masterAddress == "127.0.0.1" || o.masterAddress == "localhost")
        return c10d::ProcessGroupGloo::createDeviceForHostname (
            "127.0.0.1"); // one machine: loopback, whatever the hostname says
    return c10d::ProcessGroupGloo::createDefaultDevice();
}
} // namespace

World::World (const WorldOptions& options) : opts (options), group (std::make_unique<Group>())
{
    if (! opts.distributed())
        return;
    guarded (*this, "the rendezvous at " + opts.masterAddress + ":" + std::to_string (opts.masterPort),
             [this]
             {
                 c10d::TCPStoreOptions storeOptions;
                 storeOptions.port = uint16_t (opts.masterPort);
                 storeOptions.isServer = opts.rank == 0;
                 storeOptions.numWorkers = std::size_t (opts.size);
                 storeOptions.waitWorkers = true;
                 storeOptions.timeout = millisecondsOf (opts.timeoutSeconds);
                 group->store = c10::make_intrusive<c10d::TCPStore> (opts.masterAddress, storeOptions);
                 auto glooOptions = c10d::ProcessGroupGloo::Options::create (millisecondsOf (opts.timeoutSeconds));
                 glooOptions->devices.push_back (glooDevice (opts));
                 group->gloo =
                     c10::make_intrusive<c10d::ProcessGroupGloo> (group->store, opts.rank, opts.size, glooOptions);
             });
}

World::~World() = default;

void World::sum (std::vector<torch::Tensor>& tensors, const std::string& what)
{
    if (! opts.distributed() || tensors.empty())
        return;
    guarded (*this, "the all-reduce of " + what,
             [&]
             {
                 std::vector<c10::intrusive_ptr<c10d::Work>> pending;
                 for (auto& t : tensors)
                 {
                     std::vector<at::Tensor> one { t };
                     pending.push_back (group->gloo->allreduce (one));
                 }
                 for (auto& work : pending)
                     work->wait();
             });
}

void World::broadcast (std::vector<torch::Tensor>& tensors, const std::string& what)
{
    if (! opts.distributed())
        return;
    guarded (*this, "the broadcast of " + what,
             [&]
             {
                 for (auto& t : tensors)
                 {
                     auto flat = t.contiguous();
                     std::vector<at::Tensor> one { flat };
                     group->gloo->broadcast (one)->wait();
                     if (! flat.is_same (t))
                         t.copy_ (flat);
                 }
             });
}

std::string World::broadcastText (const std::string& text, const std::string& what)
{
    if (! opts.distributed())
        return text;
    std::vector<torch::Tensor> length { torch::full ({ 1 }, int64_t (text.size()), torch::kInt64) };
    broadcast (length, what + " (its length)");
    const auto n = length[0].item<int64_t>();
    if (n == 0)
        return {}; // every rank knows: no second broadcast
    std::vector<torch::Tensor> bytes { torch::zeros ({ n }, torch::kUInt8) };
    if (isMain())
        std::memcpy (bytes[0].data_ptr(), text.data(), std::size_t (n));
    broadcast (bytes, what);
    return std::string (static_cast<const char*> (bytes[0].data_ptr()), std::size_t (n));
}

void World::requireSame (const std::string& what, const std::string& value)
{
    if (! opts.distributed())
        return;
    const auto key = "same/" + std::to_string (group->keys++) + "/";
    std::string mainValue;
    guarded (*this, "the comparison of " + what,
             [&]
             {
                 group->store->set (key + std::to_string (opts.rank),
                                    std::vector<uint8_t> (value.begin(), value.end()));
                 const auto bytes = group->store->get (key + "0");
                 mainValue.assign (bytes.begin(), bytes.end());
             });
    std::vector<torch::Tensor> differs { torch::zeros ({ opts.size }, torch::kFloat32) };
    differs[0][opts.rank] = mainValue == value ? 0.0f : 1.0f;
    sum (differs, "the comparison of " + what);
    for (int r = 1; r < opts.size; ++r)
        if (differs[0][r].item<float>() > 0.0f)
        {
            std::string theirs;
            guarded (*this, "the comparison of " + what,
                     [&]
                     {
                         const auto bytes = group->store->get (key + std::to_string (r));
                         theirs.assign (bytes.begin(), bytes.end());
                     });
            throw Error ("distributed training: rank " + std::to_string (r) + "'s " + what
                         + " differs from rank 0's (every process must run the same command on the same data): "
                         + differences (mainValue, theirs, r));
        }
}

void World::requireClose (const std::string& what, double value, double tolerance)
{
    if (! opts.distributed())
        return;
    std::vector<torch::Tensor> values { torch::zeros ({ opts.size }, torch::kFloat64) };
    values[0][opts.rank] = value;
    sum (values, "the comparison of " + what);
    const auto lowest = values[0].min().item<double>(), highest = values[0].max().item<double>();
    if (highest - lowest > tolerance * std::max (1.0, std::abs (highest)))
        throw Error ("distributed training: the ranks' " + what + " disagree (" + std::to_string (lowest) + " to "
                     + std::to_string (highest) + "): the processes have diverged");
}

} // namespace ictus::cli
