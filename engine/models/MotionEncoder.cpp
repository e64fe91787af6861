#include "models/MotionEncoder.h"

#include "ictus/Error.h"
#include "ictus/Types.h"

namespace ictus
{

namespace
{
constexpr int nodes = layout::joints;

void checkMotion (const torch::Tensor& motion)
{
    if (motion.dim() != 4 || motion.size (2) != nodes || motion.size (3) != 2 || motion.size (1) < 1)
        throw Error ("MotionEncoder", "bad motion shape", "(B, T, 13, 2)", std::string (c10::str (motion.sizes())));
}
} // namespace

torch::Tensor conductorGraph()
{
    static const int edges[][2] = { { 0, 1 }, { 0, 2 }, { 1, 3 }, { 2, 4 },  { 0, 5 },   { 0, 6 },  { 5, 6 },
                                    { 5, 7 }, { 7, 9 }, { 6, 8 }, { 8, 10 }, { 11, 12 }, { 5, 11 }, { 6, 12 } };
    auto adj = torch::eye (nodes);
    for (const auto& e : edges)
    {
        adj[e[0]][e[1]] = 1.0f;
        adj[e[1]][e[0]] = 1.0f;
    }
    return (adj / adj.sum (0, true)).unsqueeze (0); // column j divided by deg(j)
}

StGcnBlockImpl::GraphConvImpl::GraphConvImpl (int64_t cin, int64_t cout)
{
    conv = register_module ("conv", torch::nn::Conv2d (torch::nn::Conv2dOptions (cin, cout, 1)));
}

StGcnBlockImpl::StGcnBlockImpl (int64_t cin, int64_t cout, bool residual) : hasResidual (residual)
{
    check (! residual || cin == cout, "StGcnBlock: an identity residual needs cin == cout");
    gcn = register_module ("gcn", std::make_shared<GraphConvImpl> (cin, cout));
    tcn = register_module (
        "tcn",
        torch::nn::Sequential (SyncableBatchNorm2d (cout), torch::nn::ReLU(),
                               torch::nn::Conv2d (torch::nn::Conv2dOptions (cout, cout, { 3, 1 }).padding ({ 1, 0 })),
                               SyncableBatchNorm2d (cout), torch::nn::Dropout (0.0)));
}

torch::Tensor StGcnBlockImpl::forward (const torch::Tensor& x, const torch::Tensor& adjacency)
{
    auto y = gcn->conv->forward (x);
    y = torch::matmul (y, adjacency); // y[n,c,t,w] = sum_v y[n,c,t,v] * A[v,w]
    y = tcn->forward (y);
    return torch::relu (hasResidual ? y + x : y);
}

StGcnImpl::StGcnImpl()
{
    A = register_buffer ("A", conductorGraph());
    data_bn = register_module ("data_bn", SyncableBatchNorm1d (nodes * 2));
    st_gcn_networks = register_module ("st_gcn_networks", torch::nn::ModuleList());
    edge_importance = register_module ("edge_importance", torch::nn::ParameterList());
    for (int i = 0; i < 10; ++i)
    {
        st_gcn_networks->push_back (StGcnBlock (i == 0 ? 2 : 32, 32, i != 0));
        edge_importance->append (torch::ones ({ 1, nodes, nodes }));
    }
    fcn = register_module ("fcn", torch::nn::Conv2d (torch::nn::Conv2dOptions (256, 32, 1)));
}

torch::Tensor StGcnImpl::forward (const torch::Tensor& motion, std::vector<torch::Tensor>* features)
{
    const auto n = motion.size (0), t = motion.size (1);
    // (B, T, V, C) -> (B, V*C, T) with channel v*2 + c, as the reference's (N*M, V*C, T) view with M = 1.
    auto x = data_bn->forward (motion.reshape ({ n, t, nodes * 2 }).transpose (1, 2));
    auto collect = [&] (const torch::Tensor& y)
    {
        if (features)
            features->push_back (y.permute ({ 0, 1, 3, 2 }).reshape ({ n, -1, t }));
    };
    x = x.reshape ({ n, nodes, 2, t }).permute ({ 0, 2, 3, 1 }).contiguous(); // (N, C, T, V)
    if (features)
        features->push_back (x.permute ({ 0, 3, 1, 2 }).reshape ({ n, nodes * 2, t }));
    for (size_t i = 0; i < st_gcn_networks->size(); ++i)
    {
        x = st_gcn_networks[i]->as<StGcnBlock>()->forward (x, A[0] * edge_importance[i][0]);
        collect (x);
    }
    return x;
}

MotionEncoderImpl::MotionEncoderImpl()
{
    st_gcn = register_module ("st_gcn", StGcn());
    fc = register_module ("fc", torch::nn::Sequential (torch::nn::Conv1d (torch::nn::Conv1dOptions (32 * nodes, 64, 1)),
                                                       SyncableBatchNorm1d (64)));
}

torch::Tensor MotionEncoderImpl::head (const torch::Tensor& trunk)
{
    const auto n = trunk.size (0), t = trunk.size (2);
    const auto flat = trunk.permute ({ 0, 2, 1, 3 }).reshape ({ n, t, 32 * nodes }); // index c*13 + v
    return fc->forward (flat.transpose (1, 2)).transpose (1, 2);
}

torch::Tensor MotionEncoderImpl::forward (const torch::Tensor& motion)
{
    checkMotion (motion);
    return head (st_gcn->forward (motion));
}

std::vector<torch::Tensor> MotionEncoderImpl::features (const torch::Tensor& motion)
{
    checkMotion (motion);
    std::vector<torch::Tensor> maps;
    const auto out = head (st_gcn->forward (motion, &maps));
    maps.push_back (out.transpose (1, 2));
    return maps;
}

} // namespace ictus
