// The overload set of lambdas for std::visit: std::visit(Overloaded{[](A&) {}, ...}, v).
#pragma once

namespace thicket::core {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace thicket::core
