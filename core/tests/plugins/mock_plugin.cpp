// A valid plugin for the loader tests: one image source that yields two blank frames.
#include <humanpt/errors.hpp>
#include <humanpt/plugin_api.hpp>

#include <stdexcept>

namespace {

class BlankSource final : public humanpt::ImageSource {
 public:
  explicit BlankSource(const humanpt::ComponentContext&) {}
  humanpt::GrabStatus grab(humanpt::Frame& f) override {
    if (n_ == 2) return humanpt::GrabStatus::EndOfStream;
    f.image = cv::Mat(4, 4, CV_8UC1, cv::Scalar(n_));
    f.index = static_cast<std::uint64_t>(n_++);
    f.name = "blank";
    return humanpt::GrabStatus::Ok;
  }
  std::string last_error() const override { return ""; }

 private:
  int n_ = 0;
};

// Factories that fail the way a device that cannot be opened does: the host must be able to report the
// exception after this library's last handle is gone.
void* throw_input_error(const humanpt::ComponentContext&) {
  throw humanpt::InputError("camera /dev/video9: cannot open (as the mock is told to)");
}
void* throw_runtime_error(const humanpt::ComponentContext&) { throw std::runtime_error("mock runtime failure"); }
void* throw_int(const humanpt::ComponentContext&) { throw 42; }

const humanpt::ComponentDescriptor kComponents[] = {
    {"blank", humanpt::Role::ImageSource, &humanpt::make_component<humanpt::ImageSource, BlankSource>},
    {"throws_input", humanpt::Role::ImageSource, &throw_input_error},
    {"throws_runtime", humanpt::Role::ImageSource, &throw_runtime_error},
    {"throws_int", humanpt::Role::ImageSource, &throw_int},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("mock", kComponents)
