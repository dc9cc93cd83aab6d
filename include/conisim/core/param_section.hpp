#pragma once
// One parameter section whose type is known only to the code that registered it: a planner's
// options in the planner registry, a plugin's own parameters. It holds a copy of any copyable
// struct with visit() (fields.hpp) and, when that struct has one, its validate(); the config
// component reads and writes it through FieldVisitor (field_visitor.hpp) like any built-in struct.
#include <any>
#include <type_traits>
#include <utility>

#include "conisim/core/field_visitor.hpp"

namespace conisim {

class ParamSection {
 public:
  ParamSection() = default;  // no fields: any key below it is an unknown key

  template <class P> static ParamSection of(P defaults = P{}) {
    ParamSection s;
    s.value_ = std::move(defaults);
    s.visit_ = [](std::any& a, FieldVisitor& v) {
      ErasingVisitor e(v);
      std::any_cast<P&>(a).visit(e);
    };
    if constexpr (requires(const P& p) { p.validate(); })
      s.validate_ = [](const std::any& a) { std::any_cast<const P&>(a).validate(); };
    return s;
  }

  bool empty() const { return !value_.has_value(); }
  template <class P> bool holds() const { return std::any_cast<P>(&value_) != nullptr; }
  /// The values, as the type the section was made of (std::bad_any_cast for another type).
  template <class P> const P& get() const { return std::any_cast<const P&>(value_); }
  template <class P> P& get() { return std::any_cast<P&>(value_); }
  /// The struct's own validate(), if it has one (throws ValidationError with a relative key).
  void validate() const {
    if (validate_) validate_(value_);
  }
  /// Walks the fields with a template visitor (the loader's reader and writer).
  template <class A> void visit(A& a) {
    if (!visit_) return;
    ForwardingVisitor<A> f(a);
    visit_(value_, f);
  }

 private:
  std::any value_;
  void (*visit_)(std::any&, FieldVisitor&) = nullptr;
  void (*validate_)(const std::any&) = nullptr;
};

}  // namespace conisim
