// A valid plugin for the loader tests: one image source that yields two blank frames.
#include <humanpt/plugin_api.hpp>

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

const humanpt::ComponentDescriptor kComponents[] = {
    {"blank", humanpt::Role::ImageSource, &humanpt::make_component<humanpt::ImageSource, BlankSource>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("mock", kComponents)
