#include "models/StateDict.h"

#include "ictus/Error.h"

#include <map>
#include <set>

namespace ictus
{

namespace
{
std::string listed (const std::vector<std::string>& keys)
{
    std::string s;
    for (size_t i = 0; i < keys.size() && i < 30; ++i)
        s += (i ? ", " : "") + keys[i];
    if (keys.size() > 30)
        s += ", ... (" + std::to_string (keys.size()) + " in all)";
    return s;
}

std::string shapeText (const torch::Tensor& t)
{
    return std::string (c10::str (t.sizes()));
}
} // namespace

NamedTensors stateDict (const torch::nn::Module& module)
{
    NamedTensors out;
    for (const auto& item : module.named_parameters (true))
        out.emplace_back (item.key(), item.value());
    for (const auto& item : module.named_buffers (true))
        out.emplace_back (item.key(), item.value());
    return out;
}

void loadStateDict (torch::nn::Module& module, const NamedTensors& tensors, const std::string& source)
{
    std::map<std::string, torch::Tensor> given;
    std::vector<std::string> unexpected, missing, mismatched;
    for (const auto& [key, t] : tensors)
        given[key] = t;
    const auto targets = stateDict (module);
    std::set<std::string> known;
    for (const auto& [key, t] : targets)
    {
        known.insert (key);
        const auto it = given.find (key);
        if (it == given.end())
            missing.push_back (key);
        else if (it->second.sizes() != t.sizes())
            mismatched.push_back (key + " " + shapeText (it->second) + " vs " + shapeText (t));
    }
    for (const auto& [key, t] : tensors)
        if (! known.count (key))
            unexpected.push_back (key);
    if (! missing.empty())
        throw Error (source, "missing keys: " + listed (missing));
    if (! unexpected.empty())
        throw Error (source, "unexpected keys: " + listed (unexpected));
    if (! mismatched.empty())
        throw Error (source, "shape mismatch (file vs model): " + listed (mismatched));
    torch::NoGradGuard noGrad;
    for (auto& [key, t] : targets)
        t.copy_ (given[key].to (t.scalar_type()));
}

} // namespace ictus
