#pragma once

#include "models/SyncableBatchNorm.h"

#include <torch/torch.h>

#include <vector>

namespace ictus
{

/** The 13-node ConductorMotion graph (spec §3.2): self loops plus head, fake-neck, upper-body and torso edges,
    normalised as adj . D^-1 (A[i][j] = adj[i][j] / deg(j)); shape (1, 13, 13). */
torch::Tensor conductorGraph();

/** One ST-GCN block (spec §3.2): 1x1 graph conv with learnable edge importance outside, BN-ReLU-(3,1) conv-BN
    temporal conv, optional identity residual, final ReLU. Names: `gcn.conv.*`, `tcn.{0,2,3}.*`. */
class StGcnBlockImpl : public torch::nn::Module
{
public:
    /** A block from cin to cout channels; residual means an identity residual (cin must equal cout). */
    StGcnBlockImpl (int64_t cin, int64_t cout, bool residual);

    /** x (N, cin, T, V) with the effective adjacency (V, V) -> (N, cout, T, V). */
    torch::Tensor forward (const torch::Tensor& x, const torch::Tensor& adjacency);

private:
    bool hasResidual;
    torch::nn::Sequential tcn { nullptr };
    struct GraphConvImpl : torch::nn::Module
    {
        GraphConvImpl (int64_t cin, int64_t cout);
        torch::nn::Conv2d conv { nullptr };
    };
    std::shared_ptr<GraphConvImpl> gcn;
};
TORCH_MODULE (StGcnBlock);

/** The ST-GCN trunk (the reference `st_gcn` submodule): buffer `A`, `data_bn`, ten `st_gcn_networks`, their
    `edge_importance`, and the unused `fcn` (kept because the public checkpoint holds it). */
class StGcnImpl : public torch::nn::Module
{
public:
    /** Builds the trunk with PyTorch's default initialisation and edge importance at ones. */
    StGcnImpl();

    /** (B, T, 13, 2) motion -> (B, 32, T, 13), optionally appending data_bn's and every block's output as (B, C*V,
        T). */
    torch::Tensor forward (const torch::Tensor& motion, std::vector<torch::Tensor>* features = nullptr);

private:
    torch::Tensor A;
    SyncableBatchNorm data_bn { nullptr };
    torch::nn::ModuleList st_gcn_networks { nullptr };
    torch::nn::ParameterList edge_importance { nullptr };
    torch::nn::Conv2d fcn { nullptr };
};
TORCH_MODULE (StGcn);

/** The contrastive stage's motion encoder (spec §3.2): (B, T, 13, 2) -> (B, T, 64), 78,702 parameters.
    Names equal the reference keys under `motion_encoder.`: `st_gcn.*` and `fc.{0,1}.*`. */
class MotionEncoderImpl : public torch::nn::Module
{
public:
    /** Builds the encoder with PyTorch's default initialisation. */
    MotionEncoderImpl();

    /** (B, T, 13, 2) motion -> (B, T, 64) features. Throws ictus::Error on a bad shape. */
    torch::Tensor forward (const torch::Tensor& motion);

    /** The reference features(): 12 maps, data_bn then the 10 blocks as (B, C*V, T), last the embedding as (B, 64,
        T). */
    std::vector<torch::Tensor> features (const torch::Tensor& motion);

private:
    StGcn st_gcn { nullptr };
    torch::nn::Sequential fc { nullptr };
    torch::Tensor head (const torch::Tensor& trunk);
};
TORCH_MODULE (MotionEncoder);

} // namespace ictus
