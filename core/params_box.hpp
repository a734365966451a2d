// SPDX-License-Identifier: Apache-2.0
// A Params section whose type is chosen at run time (a mission kit's own parameters): the
// visit() protocol of core/msg/params.hpp behind one virtual per visitor, so a configuration can
// hold "the mission's section" without listing every mission's struct. Copyable (deep copy).
#pragma once
#include <memory>
#include <typeinfo>

#include "core/param_loader.hpp"

namespace swiftlet {

class ParamsBox {
 public:
  ParamsBox() = default;
  template <class P>
  static ParamsBox of(P value = P{}) {
    ParamsBox b;
    b.impl_ = std::make_unique<Impl<P>>(std::move(value));
    return b;
  }
  ParamsBox(const ParamsBox& o) : impl_(o.impl_ ? o.impl_->clone() : nullptr) {}
  ParamsBox& operator=(const ParamsBox& o) {
    impl_ = o.impl_ ? o.impl_->clone() : nullptr;
    return *this;
  }
  ParamsBox(ParamsBox&&) noexcept = default;
  ParamsBox& operator=(ParamsBox&&) noexcept = default;

  bool empty() const { return impl_ == nullptr; }
  // The boxed struct; throws std::bad_cast if it is not a P (a kit asking for another kit's type).
  template <class P>
  P& as() {
    if (impl_ == nullptr || impl_->type() != typeid(P)) throw std::bad_cast();
    return static_cast<Impl<P>&>(*impl_).value;
  }
  template <class P>
  const P& as() const {
    return const_cast<ParamsBox&>(*this).as<P>();
  }

  // The visit() protocol, so v.section("name", box) works with every visitor of core/.
  void visit(YamlParamReader& v) { impl_->visit(v); }
  void visit(ParamPrinter& v) { impl_->visit(v); }
  void visit(ParamJsonWriter& v) { impl_->visit(v); }
  void visit(ParamLister& v) { impl_->visit(v); }
  void valid(ParamReport& report) const { impl_->valid(report); }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> clone() const = 0;
    virtual const std::type_info& type() const = 0;
    virtual void visit(YamlParamReader& v) = 0;
    virtual void visit(ParamPrinter& v) = 0;
    virtual void visit(ParamJsonWriter& v) = 0;
    virtual void visit(ParamLister& v) = 0;
    virtual void valid(ParamReport& report) const = 0;
  };
  template <class P>
  struct Impl final : Base {
    explicit Impl(P v) : value(std::move(v)) {}
    std::unique_ptr<Base> clone() const override { return std::make_unique<Impl>(value); }
    const std::type_info& type() const override { return typeid(P); }
    void visit(YamlParamReader& v) override { value.visit(v); }
    void visit(ParamPrinter& v) override { value.visit(v); }
    void visit(ParamJsonWriter& v) override { value.visit(v); }
    void visit(ParamLister& v) override { value.visit(v); }
    void valid(ParamReport& report) const override {
      if constexpr (requires { value.valid(report); }) value.valid(report);
    }
    P value;
  };
  std::unique_ptr<Base> impl_;
};

}  // namespace swiftlet
