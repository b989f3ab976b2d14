import torch

from icub_drake.perception.networks import ARCHS, AlexNet6, PaperEstimator, SharedTrunkNet


def test_paper_alexnet_is_5_conv_3_fc_with_dropout_and_6_outputs():
    net = AlexNet6()
    convs = [m for m in net.modules() if isinstance(m, torch.nn.Conv2d)]
    fcs = [m for m in net.modules() if isinstance(m, torch.nn.Linear)]
    drops = [m for m in net.modules() if isinstance(m, torch.nn.Dropout)]
    assert len(convs) == 5 and len(fcs) == 3 and [d.p for d in drops] == [0.5, 0.5]
    assert [f.out_features for f in fcs] == [4096, 4096, 6]
    # AlexNet's parameter count with a 6-way output layer (Caffe grouping): 60 965 224 − 4 096 × 994 − 994.
    assert sum(p.numel() for p in net.parameters()) == 56_892_806
    with torch.no_grad():
        y = PaperEstimator().eval()(torch.zeros(1, 3, 227, 227))
    assert {k: tuple(v.shape) for k, v in y.items()} == {"pos": (1, 6), "ang": (1, 6), "task": (1, 2),
                                                         "fc2": (1, 4096), "fc2_angles": (1, 4096)}


def test_default_network_heads_and_size():
    net = SharedTrunkNet().eval()
    with torch.no_grad():
        y = net(torch.zeros(2, 3, 96, 160))
    assert {k: tuple(v.shape) for k, v in y.items()} == {"pos": (2, 6), "ang": (2, 6), "task": (2, 2), "fc2": (2, 128)}
    assert sum(p.numel() for p in net.parameters()) < 1_000_000  # < 4 MB of float32 weights
    assert ARCHS["default"].size == (160, 96) and ARCHS["paper"].size == (227, 227)
