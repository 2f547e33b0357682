// Bindings of rcc/gate: the supervisor's LCM receive path (lcm_gate.h), which checks every
// message on a gated subscription in C++ (packet_gate.h) and hands Python only the ones that pass.
// Each call releases the GIL while it runs C++; wait() returns (status, [(key, channel, bytes)]).
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "rcc/gate/lcm_gate.h"

namespace py = pybind11;

namespace rcc::bindings {
namespace {

using gate::LcmGate;

template <std::size_t N>
std::optional<std::array<uint8_t, N>> fixed_bytes(const std::optional<py::bytes>& value, const char* what) {
  if (!value) return std::nullopt;
  const std::string text = *value;
  if (text.size() != N) {
    throw std::invalid_argument(std::string(what) + " must be " + std::to_string(N) + " bytes, not " +
                                std::to_string(text.size()));
  }
  std::array<uint8_t, N> out{};
  std::memcpy(out.data(), text.data(), N);
  return out;
}

py::tuple batch_to_python(LcmGate::Batch batch) {
  py::list messages;
  for (const LcmGate::Delivery& d : batch.messages) {
    messages.append(py::make_tuple(d.key, d.channel,
                                   py::bytes(reinterpret_cast<const char*>(d.data.data()), d.data.size())));
  }
  return py::make_tuple(batch.status, messages);
}

void open(LcmGate& lcm_gate, const std::string& key, const std::optional<py::bytes>& fingerprint,
          bool session, bool anonymous) {
  const gate::Rule rule{fixed_bytes<gate::kFingerprintBytes>(fingerprint, "fingerprint"), session, anonymous};
  py::gil_scoped_release release;
  lcm_gate.open(key, rule);
}

void set_keys(LcmGate& lcm_gate, const std::optional<py::bytes>& long_term,
              const std::optional<py::bytes>& session) {
  const gate::Keys keys{fixed_bytes<32>(long_term, "long_term"), fixed_bytes<32>(session, "session")};
  py::gil_scoped_release release;
  lcm_gate.set_keys(keys);
}

int publish(LcmGate& lcm_gate, const std::string& channel, const py::bytes& data) {
  const std::string bytes = data;
  py::gil_scoped_release release;
  return lcm_gate.publish(channel, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

py::tuple wait(LcmGate& lcm_gate, int timeout_ms) {
  LcmGate::Batch batch;
  {
    py::gil_scoped_release release;
    batch = lcm_gate.wait(timeout_ms);
  }
  return batch_to_python(std::move(batch));
}

}  // namespace

void init_gate(py::module_& m) {
  constexpr auto kRelease = py::call_guard<py::gil_scoped_release>();
  py::class_<LcmGate>(m, "LcmGate",
                      "The supervisor's LCM receive path: messages checked in C++ before Python")
      .def(py::init<const std::string&, bool>(), py::arg("url"), py::arg("channel_filter") = true,
           "One LCM instance on the URL (RuntimeError when LCM cannot open it); channel_filter: on "
           "udpm the socket's kernel filter of the subscribed channels")
      .def("open", &open, py::arg("key"), py::arg("fingerprint"), py::arg("session") = false,
           py::arg("anonymous") = false,
           "Subscribe to a channel or pattern; fingerprint None passes every message unchecked")
      .def("close", &LcmGate::close, py::arg("key"), kRelease, "End the key's subscription")
      .def("set_capacity", &LcmGate::set_capacity, py::arg("key"), py::arg("capacity"), kRelease,
           "The LCM queue length of the key's subscription")
      .def("set_keys", &set_keys, py::arg("long_term"), py::arg("session"),
           "The long-term and session keys (32 bytes each, or None) the next checks use")
      .def("wait", &wait, py::arg("timeout_ms"),
           "Handle messages until one passes or timeout_ms: (status, [(key, channel, bytes)])")
      .def("shutdown", &LcmGate::shutdown, kRelease,
           "End the receive thread, close the socket and the subscriptions")
      .def("publish", &publish, py::arg("channel"), py::arg("data"), "LCM publish (thread-safe)")
      .def("drops", &LcmGate::drops, kRelease, "channel -> reason -> messages dropped");
}

}  // namespace rcc::bindings
