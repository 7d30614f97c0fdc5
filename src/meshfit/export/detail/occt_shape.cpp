#include "meshfit/export/detail/occt_shape.h"

#include <Message.hxx>
#include <Message_Messenger.hxx>

namespace meshfit {

BrepShape::BrepShape() : impl_(std::make_unique<Impl>()) {}
BrepShape::BrepShape(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BrepShape::~BrepShape() = default;
BrepShape::BrepShape(BrepShape&&) noexcept = default;
BrepShape& BrepShape::operator=(BrepShape&&) noexcept = default;

namespace detail {

BrepShape wrap_shape(TopoDS_Shape shape) {
  auto impl = std::make_unique<BrepShape::Impl>();
  impl->shape = std::move(shape);
  return BrepShape(std::move(impl));
}

void silence_occt() {
  static std::once_flag once;
  std::call_once(once, [] { Message::DefaultMessenger()->ChangePrinters().Clear(); });
}

std::mutex& data_exchange_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace detail
}  // namespace meshfit
