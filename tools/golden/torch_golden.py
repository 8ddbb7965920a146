#!/usr/bin/python3
"""Golden outputs of a small network of the thesis's shape, computed by PyTorch (Debian's
python3-torch), for the intent engine's golden test. Run with /usr/bin/python3:
    /usr/bin/python3 tools/golden/torch_golden.py > tests/data/torch_golden.json
Weights are written in PyTorch's own layouts (weight_ih (4u, in), gate order i, f, g, o,
two biases; Linear weight (out, in)); the test converts them itself."""
import json

import torch

torch.manual_seed(20240601)
torch.set_num_threads(1)


class Net(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.l1 = torch.nn.LSTM(2, 16, batch_first=True)
        self.l2 = torch.nn.LSTM(16, 8, batch_first=True)
        self.f1 = torch.nn.Linear(8, 4)
        self.f2 = torch.nn.Linear(4, 1)

    def forward(self, x):
        y, _ = self.l1(x)
        y, _ = self.l2(y)
        y = torch.tanh(self.f1(y[:, -1, :]))
        return torch.sigmoid(self.f2(y)).squeeze(1)


net = Net().eval()
with torch.no_grad():  # larger weights than the default init, as after training: outputs spread out
    for p in net.parameters():
        p.mul_(4.0)
x = torch.rand(5, 40, 2) * 3.0 - 1.5
with torch.no_grad():
    y = net(x)
state = {k: v.detach().double().flatten().tolist() for k, v in net.state_dict().items()}
print(json.dumps({"torch_version": torch.__version__, "batch": 5, "window": 40, "features": 2,
                  "weights": state, "input": x.double().flatten().tolist(),
                  "output": y.double().tolist()}))
