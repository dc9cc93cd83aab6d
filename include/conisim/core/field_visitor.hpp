#pragma once
// Field lists seen through a virtual interface. A struct's `template <class A> void visit(A& a)`
// (fields.hpp) is instantiated for each visitor type the config component has; a section whose
// type that component cannot know at compile time (a registered planner's, a plugin's) is visited
// through FieldVisitor instead, so its keys get the same located errors, ranges, units and
// resolved-config dump as a built-in struct's (docs/extending.md).
//
//   erase_section(params)      a struct with visit() -> ErasedSection (a pointer and a thunk)
//   ErasedSection::visit(a)    walks it with any template visitor `a` (the loader's Reader/Writer)
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

/// An enum (or a name chosen from a list known only at run time) as an index into its labels.
struct LabelField {
  std::size_t index = 0;
  std::vector<std::string> labels;
};

/// A mapping of names to scalars whose keys no struct declares (a Python planner's own
/// parameters, planner.python.params): each value kept as the text it was written with.
struct ScalarMap {
  std::vector<std::pair<std::string, std::string>> entries;  // in the order written
};

/// A fixed-size vector of doubles (an Eigen::Vector3d, say) without naming Eigen.
struct FixedVectorRef {
  double* data = nullptr;
  int size = 0;
};

class FieldVisitor;

/// A struct with visit(), type-erased: visit(a) walks its fields with a template visitor `a`.
struct ErasedSection {
  void* object = nullptr;
  void (*visit_fn)(void* object, FieldVisitor& v) = nullptr;
  template <class A> void visit(A& a);
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void field(const char* key, double& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, int& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, std::int64_t& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, std::uint64_t& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, bool& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, std::string& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, std::vector<double>& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, FixedVectorRef v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, LabelField& v, const char* unit, const Check& check) = 0;
  virtual void field(const char* key, ScalarMap& v, const char* unit, const Check& check) = 0;
  virtual void section(const char* key, ErasedSection s) = 0;
};

namespace detail {
template <class T, class = void> struct is_fixed_vector : std::false_type {};
template <class T>
struct is_fixed_vector<T, std::void_t<decltype(T::RowsAtCompileTime), decltype(std::declval<T&>().data())>>
    : std::bool_constant<(T::RowsAtCompileTime > 0) && std::is_same_v<typename T::Scalar, double>> {};
}  // namespace detail

template <class S> ErasedSection erase_section(S& s);

/// Adapts a struct's template visit() to a FieldVisitor: each field reaches the matching virtual.
class ErasingVisitor {
 public:
  explicit ErasingVisitor(FieldVisitor& v) : v_(v) {}
  template <class T> void operator()(const char* key, T& f, const char* unit, const Check& check) {
    if constexpr (std::is_enum_v<T>) {
      LabelField l;
      for (const auto& item : enum_labels(T{})) {
        if (item.value == f) l.index = l.labels.size();
        l.labels.emplace_back(item.label);
      }
      v_.field(key, l, unit, check);
      f = enum_labels(T{})[l.index].value;
    } else if constexpr (detail::is_fixed_vector<T>::value) {
      v_.field(key, FixedVectorRef{f.data(), static_cast<int>(T::RowsAtCompileTime)}, unit, check);
    } else {
      v_.field(key, f, unit, check);
    }
  }
  template <class S> void operator()(const char* key, S& section) { v_.section(key, erase_section(section)); }

 private:
  FieldVisitor& v_;
};

template <class S> ErasedSection erase_section(S& s) {
  if constexpr (std::is_same_v<S, ErasedSection>) {
    return s;
  } else {
    return {&s, [](void* o, FieldVisitor& v) {
              ErasingVisitor e(v);
              static_cast<S*>(o)->visit(e);
            }};
  }
}

/// The other direction: a template visitor `A` behind the FieldVisitor interface.
template <class A> class ForwardingVisitor final : public FieldVisitor {
 public:
  explicit ForwardingVisitor(A& a) : a_(a) {}
  void field(const char* key, double& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, int& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, std::int64_t& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, std::uint64_t& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, bool& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, std::string& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, std::vector<double>& v, const char* unit, const Check& c) override {
    a_(key, v, unit, c);
  }
  void field(const char* key, FixedVectorRef v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, LabelField& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void field(const char* key, ScalarMap& v, const char* unit, const Check& c) override { a_(key, v, unit, c); }
  void section(const char* key, ErasedSection s) override { a_(key, s); }

 private:
  A& a_;
};

template <class A> void ErasedSection::visit(A& a) {
  if (!visit_fn) return;
  ForwardingVisitor<A> f(a);
  visit_fn(object, f);
}

}  // namespace conisim
