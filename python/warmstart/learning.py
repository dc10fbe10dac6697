"""warmstart.learning: PyTorch models for the `neural` initializer (docs/python.md, "Models from
PyTorch").

  from warmstart import learning
  data = learning.ExpertDataset("data/poles-train", mirror=True)   # torch Dataset of the shards
  depth, inertial = learning.encode(observation)                    # what `neural` feeds a network
  net = learning.NeoNet.from_model("models/neo-poles.pt")           # the shipped network in torch
  learning.export_torchscript("models/neo-poles.pt", "out/neo-ts.pt")  # + out/neo-ts.json
  learning.write_model_card("out/mine.pt", interface, data=data, training={...})

A TorchScript module is a `neural` model when the model card beside it (NAME.json for NAME.pt)
has a "torchscript" section: forward(depth [B, 1, H, W] float32 metres, inertial [B, 24] float32)
-> [B, k * (D (M-1) + M)], per hypothesis the body-frame waypoints (column-major) then the M
duration outputs. The harness feeds it exactly encode()'s tensors.
"""
import json
import os
import shlex
import sys

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from . import _core

_l = _core.learning

INERTIAL_SIZE = _l.INERTIAL_SIZE
INERTIAL_LAYOUT = _l.INERTIAL_LAYOUT
TORCHSCRIPT_FORMAT = _l.TORCHSCRIPT_FORMAT
CARD_SCHEMA = "warmstart.model-card/1"

__all__ = ["ExpertDataset", "NeoNet", "encode", "export_torchscript", "interface_of",
           "model_card_path", "write_model_card"]


def model_card_path(model_path):
    """The model card beside a model file: NAME.json for NAME.pt."""
    return _l.model_card_path(os.fspath(model_path))


def _resolve(model_path):
    """model_path as the `neural` initializer finds it: as given, else under $WARMSTART_SOURCE_DIR."""
    path = os.fspath(model_path)
    if os.path.isfile(path) or os.path.isabs(path):
        return path
    source = os.environ.get("WARMSTART_SOURCE_DIR")
    if source and os.path.isfile(os.path.join(source, path)):
        return os.path.join(source, path)
    return path


def _builtin_meta(model_path):
    """The metadata of a `warmstart train` model file ({"config", "normalization"})."""
    path = _resolve(model_path)
    if not os.path.isfile(path):
        raise ValueError(f"{path}: model file not found")
    try:
        archive = torch.jit.load(path, map_location="cpu")
        meta = json.loads(archive.neo_meta_json)
    except (RuntimeError, AttributeError) as error:
        raise ValueError(f"{path}: not a warmstart NEO model (no neo_meta_json record): {error}")
    if meta.get("format") != "warmstart.neo-model/1":
        raise ValueError(f"{path}: format: expected \"warmstart.neo-model/1\", got "
                         f"{json.dumps(meta.get('format'))}")
    return archive, meta


def interface_of(model=None):
    """The "torchscript" section (a dict) that describes how the harness talks to `model`:
    None: the shipped model's input encoding; a dict: a card or its "torchscript" section; a
    path to a card (.json); a path to a model: the card beside it when it has a "torchscript"
    section, else a `warmstart train` model file (as exported by export_torchscript). Checked
    by the C++ reader (ValueError naming the key)."""
    if model is None:
        return None
    if isinstance(model, dict):
        section = model.get("torchscript", model)
        return _l.check_torchscript_interface(section)
    path = _resolve(model)
    card = path if path.endswith(".json") else model_card_path(path)
    if os.path.isfile(card):
        with open(card) as f:
            try:
                content = json.load(f)
            except json.JSONDecodeError as error:
                raise ValueError(f"{card}: not JSON: {error}")
        if isinstance(content, dict) and "torchscript" in content:
            return _l.check_torchscript_interface(content["torchscript"])
        if card == path:
            raise ValueError(f"{card}: torchscript: required key is missing")
    _, meta = _builtin_meta(path)
    return _l.interface_of_model_config(meta["config"])


def encode(observation, model=None):
    """(depth [1, 1, H, W], inertial [1, 24]) float32 numpy arrays: exactly what the `neural`
    initializer feeds the network `model` describes (see interface_of) for this observation:
    the depth image downsampled to the network's input (metres, clipped to max range), the
    inertial vector warmstart.inertial24/1, both normalised when the card's
    input.normalization says the harness does it."""
    return _l.encode(observation, interface_of(model))


# ---- the dataset -----------------------------------------------------------------------------


class ExpertDataset(torch.utils.data.Dataset):
    """The `warmstart dataset` command's shards as a torch Dataset, read and checked by the C++
    reader (every shard's FNV-1a hash against index.json; a mismatch raises ValueError naming the
    shard). Item i: (depth [1, H, W] metres, inertial [24], waypoints [D (M-1)] body frame,
    column-major, durations [M] seconds), float32 tensors: the network's raw inputs (as encode()
    gives them for a built-in model) and the expert's targets.

    mirror=True appends every sample's left-right mirror image (as `warmstart train --mirror`):
    items n..2n-1 mirror items 0..n-1. expected_index_hash: the hash of index.json the data
    must have (a model card's data.index_fnv1a64)."""

    def __init__(self, path, mirror=False, expected_index_hash=None):
        self.dir = os.fspath(path)
        arrays = _l.read_dataset(self.dir, bool(mirror))
        self.index_hash = arrays["index_hash"]
        if expected_index_hash is not None and expected_index_hash != self.index_hash:
            raise ValueError(
                f"{os.path.join(self.dir, 'index.json')}: index hash {self.index_hash}, expected "
                f"{expected_index_hash} (another dataset, or index.json was edited)")
        self.meta = arrays["meta"]
        self.mirror = bool(mirror)
        self.depth = torch.from_numpy(arrays["depth"])
        self.inertial = torch.from_numpy(arrays["inertial"])
        self.waypoints = torch.from_numpy(arrays["waypoints"])
        self.durations = torch.from_numpy(arrays["durations"])
        self.flight_index = arrays["flight_index"]
        self.replan_index = arrays["replan_index"]

    def __len__(self):
        return self.depth.shape[0]

    def __getitem__(self, i):
        return self.depth[i], self.inertial[i], self.waypoints[i], self.durations[i]

    def card_data(self):
        """The model card's "data" entry for this dataset."""
        return {"dir": self.dir, "index_fnv1a64": self.index_hash, "mirror": self.mirror}


# ---- the shipped architecture in torch --------------------------------------------------------


class ResidualBlock(nn.Module):
    """learning/model.cc's ResidualBlockImpl: conv3x3 -> [bn] -> act -> conv3x3 -> [bn], plus a
    1x1 projection when the shape changes."""

    def __init__(self, in_channels, out_channels, stride, batch_norm, slope):
        super().__init__()
        self.slope = float(slope)
        self.conv1 = nn.Conv2d(in_channels, out_channels, 3, stride, padding=1)
        self.conv2 = nn.Conv2d(out_channels, out_channels, 3, 1, padding=1)
        self.bn1 = nn.BatchNorm2d(out_channels) if batch_norm else nn.Identity()
        self.bn2 = nn.BatchNorm2d(out_channels) if batch_norm else nn.Identity()
        project = in_channels != out_channels or stride != 1
        self.shortcut = nn.Conv2d(in_channels, out_channels, 1, stride) if project else nn.Identity()
        self.shortcut_bn = (nn.BatchNorm2d(out_channels) if project and batch_norm
                            else nn.Identity())

    def forward(self, x):
        y = F.leaky_relu(self.bn1(self.conv1(x)), self.slope)
        y = self.bn2(self.conv2(y))
        return F.leaky_relu(y + self.shortcut_bn(self.shortcut(x)), self.slope)


class SmallResNet(nn.Module):
    """The small_resnet encoder: stem conv, one residual block (stride 2) per further channel
    count, global average pooling."""

    def __init__(self, config):
        super().__init__()
        channels = config["encoder_channels"]
        kernel, slope = config["stem_kernel"], config["leaky_relu_slope"]
        self.slope = float(slope)
        self.stem = nn.Conv2d(1, channels[0], kernel, config["stem_stride"],
                              padding=kernel // 2 if kernel % 2 == 1 else 0)
        self.stem_bn = nn.BatchNorm2d(channels[0]) if config["batch_norm"] else nn.Identity()
        self.blocks = nn.ModuleList(
            ResidualBlock(channels[i - 1], channels[i], 2, config["batch_norm"], slope)
            for i in range(1, len(channels)))

    def forward(self, x):
        x = F.leaky_relu(self.stem_bn(self.stem(x)), self.slope)
        for block in self.blocks:
            x = block(x)
        return x.mean(dim=[2, 3])


def _resnet18(slope):
    layers = [nn.Conv2d(1, 64, 7, 2, padding=3, bias=False), nn.BatchNorm2d(64),
              nn.LeakyReLU(slope), nn.MaxPool2d(3, 2, padding=1)]
    channels = 64
    for stage in range(4):
        out = 64 << stage
        layers += [ResidualBlock(channels, out, 1 if stage == 0 else 2, True, slope),
                   ResidualBlock(out, out, 1, True, slope)]
        channels = out
    layers += [nn.AdaptiveAvgPool2d(1), nn.Flatten()]
    return nn.Sequential(*layers), channels


class NeoNet(nn.Module):
    """The NEO network of learning/model.h, in torch: the same layers, the same forward
    (normalisation inside: depth / depth_scale, (inertial - mean) / std; the straight line added
    with waypoint_residual), returning [B, k * (D (M-1) + M)] raw outputs (waypoints, then taus).
    `config` is a ModelConfig dict (a model file's meta "config", a card's model.architecture)."""

    def __init__(self, config):
        super().__init__()
        self.config = dict(config)
        slope = float(config["leaky_relu_slope"])
        self.slope = slope
        if config["encoder"] == "resnet18":
            self.encoder, encoder_out = _resnet18(slope)
        else:
            self.encoder = SmallResNet(config)
            encoder_out = config["encoder_channels"][-1]
        self.depth_fc = nn.Linear(encoder_out, config["depth_features"])
        layers, width_in = [], INERTIAL_SIZE
        for width in config["inertial_layers"]:
            layers += [nn.Linear(width_in, width), nn.LeakyReLU(slope)]
            width_in = width
        self.inertial_mlp = nn.Sequential(*layers)
        layers, width_in = [], config["depth_features"] + config["inertial_layers"][-1]
        for width in config["head_hidden"]:
            layers += [nn.Linear(width_in, width), nn.LeakyReLU(slope)]
            width_in = width
        self.piece_count = int(config["piece_count"])
        self.dimension = int(config["dimension"])
        self.hypotheses = int(config["hypotheses"])
        self.outputs_per_hypothesis = self.dimension * (self.piece_count - 1) + self.piece_count
        layers.append(nn.Linear(width_in, self.hypotheses * self.outputs_per_hypothesis))
        self.head = nn.Sequential(*layers)
        self.waypoint_residual = bool(config["waypoint_residual"])
        self.register_buffer("inertial_mean", torch.zeros(INERTIAL_SIZE))
        self.register_buffer("inertial_std", torch.ones(INERTIAL_SIZE))
        self.register_buffer("depth_scale",
                             torch.full([1], float(config["depth_input"]["max_range_m"])))

    def forward(self, depth, inertial):
        visual = F.leaky_relu(self.depth_fc(self.encoder(depth / self.depth_scale)), self.slope)
        inert = self.inertial_mlp((inertial - self.inertial_mean) / self.inertial_std)
        out = self.head(torch.cat([visual, inert], 1))
        if self.waypoint_residual:
            start = inertial[:, 12:12 + self.dimension]
            target = inertial[:, 18:18 + self.dimension]
            parts = [start + (target - start) * (float(j) / self.piece_count)
                     for j in range(1, self.piece_count)]
            parts.append(torch.zeros([inertial.size(0), self.piece_count], dtype=inertial.dtype))
            line = torch.cat(parts, 1).unsqueeze(1)
            out = (out.view(-1, self.hypotheses, self.outputs_per_hypothesis) + line).view(
                -1, self.hypotheses * self.outputs_per_hypothesis)
        return out

    def interface(self):
        """The card's "torchscript" section for this network exported as it is."""
        return _l.interface_of_model_config(self.config)

    def set_normalization(self, normalization):
        """An InputNormalization dict (inertial_mean, inertial_std, depth_scale_m) into the
        buffers, e.g. statistics of a training set."""
        with torch.no_grad():
            self.inertial_mean.copy_(torch.tensor(normalization["inertial_mean"]))
            self.inertial_std.copy_(torch.tensor(normalization["inertial_std"]))
            self.depth_scale.fill_(float(normalization["depth_scale_m"]))

    @staticmethod
    def _torch_name(cxx_name):
        """A C++ parameter name (learning/model.cc) as this module's: stem/stem_bn/blockN of
        small_resnet live under encoder (blockN as encoder.blocks.N-1)."""
        head, _, rest = cxx_name.partition(".")
        if head in ("stem", "stem_bn"):
            return f"encoder.{cxx_name}"
        if head.startswith("block") and head[5:].isdigit():
            return f"encoder.blocks.{int(head[5:]) - 1}.{rest}"
        return cxx_name

    @classmethod
    def from_model(cls, model_path):
        """The network of a `warmstart train` model file (models/neo-poles.pt), its weights,
        batch-norm statistics and normalisation loaded, in eval mode."""
        archive, meta = _builtin_meta(model_path)
        net = cls(meta["config"])
        tensors = {}
        for name, value in list(archive.net.named_parameters()) + list(archive.net.named_buffers()):
            tensors[cls._torch_name(name)] = value.detach().clone()
        # Batch norm's num_batches_tracked is a buffer of the C++ module too.
        missing, unexpected = net.load_state_dict(tensors, strict=False)
        missing = [m for m in missing if not m.endswith("num_batches_tracked")]
        if missing or unexpected:
            raise ValueError(f"{_resolve(model_path)}: the weights do not fit the architecture in "
                             f"its metadata (missing {missing}, unexpected {unexpected})")
        net.eval()
        return net


def export_torchscript(model_path, out_path, card=None):
    """Writes the `warmstart train` model `model_path` as a TorchScript module (torch.jit.script,
    torch.jit.save) at out_path and its model card beside it (NAME.json): the source model's card
    (when there is one) plus the "torchscript" section and "exported_from". Loaded by `neural`
    with model_path=out_path, it gives the built-in path's guesses. Returns the card's path."""
    source = _resolve(model_path)
    out_path = os.fspath(out_path)
    card_path = model_card_path(out_path)
    source_card = model_card_path(source)
    if os.path.abspath(card_path) == os.path.abspath(source_card):
        raise ValueError(f"{out_path}: its card would replace the source model's card {source_card}")
    net = NeoNet.from_model(source)
    scripted = torch.jit.script(net)
    parent = os.path.dirname(out_path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    scripted.save(out_path)
    print(f"wrote {out_path}", file=sys.stderr)
    content = {}
    if card is not None:
        content = dict(card)
    elif os.path.isfile(source_card):
        with open(source_card) as f:
            content = json.load(f)
    content["schema"] = CARD_SCHEMA
    content["exported_from"] = {"model_path": source, "by": "warmstart.learning.export_torchscript",
                                "torch_version": torch.__version__}
    content["torchscript"] = net.interface()
    _write_json(card_path, content)
    return card_path


def _write_json(path, content):
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    with open(path, "w") as f:
        json.dump(content, f, indent=2, sort_keys=True)
        f.write("\n")
    print(f"wrote {path}", file=sys.stderr)


def _data_entry(data):
    if data is None:
        return None
    if isinstance(data, ExpertDataset):
        return data.card_data()
    if isinstance(data, dict):
        return dict(data)
    directory = os.fspath(data)
    with open(os.path.join(directory, "index.json"), "rb") as f:
        return {"dir": directory, "index_fnv1a64": _l.fnv1a64(f.read())}


def write_model_card(model_path, torchscript, data=None, validation=None, training=None,
                     model=None, command_line=None):
    """Writes the model card beside model_path (NAME.json) for a Python-trained TorchScript
    module, as `warmstart train` writes its own: the training command (command_line, default
    this process's: python3 and sys.argv), the data (an ExpertDataset, a dataset directory or a
    dict: dir and index_fnv1a64, the hash of its index.json), the validation data likewise,
    `training` (free-form: epochs, losses, seed...), `model` (free-form; a torch.nn.Module gives
    its parameter count and text), and the "torchscript" interface (a dict, checked by the C++
    reader; a NeoNet gives its own). Returns the card's path."""
    if torchscript is None:
        raise ValueError("write_model_card: torchscript: expected the card's \"torchscript\" "
                         "section (a dict, or a NeoNet), got None")
    if command_line is None:
        command_line = shlex.join([os.path.basename(sys.executable)] + sys.argv)
    if isinstance(model, nn.Module):
        model = {"parameter_count": sum(p.numel() for p in model.parameters()),
                 "module": str(model)}
    content = {"schema": CARD_SCHEMA,
               "command_line": command_line,
               "trainer": "python",
               "torch_version": torch.__version__,
               "data": _data_entry(data),
               "validation": _data_entry(validation),
               "training": training if training is not None else {},
               "model": model if model is not None else {},
               "torchscript": interface_of(torchscript.interface() if isinstance(torchscript, NeoNet)
                                           else torchscript)}
    path = model_card_path(model_path)
    _write_json(path, content)
    return path
