#pragma once
/// Name tables: the names of an enum's values (in files, messages and logs) written once, as a
/// table in the enum's order, with the look-ups both ways and the list that an error about an
/// unknown name gives ("expected one of a, b, c").
///
///   inline constexpr core::Named<Fruit> kFruitNames[] = {{Fruit::kApple, "apple"},
///                                                        {Fruit::kPear, "pear"}};
///   static_assert(core::names_every_value(kFruitNames, Fruit::kPear));
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace flowsculpt::core {

/// One row of a name table.
template <class E>
struct Named {
  E value;
  std::string_view name;
};

/// Whether `table` names the values 0, 1, ..., `last` of E, in that order and each once: checked
/// by a static_assert beside each table, so that a value added to the enum and not to its table
/// fails to compile (as a switch without a default warns).
template <class E, std::size_t N>
constexpr bool names_every_value(const Named<E> (&table)[N], E last) {
  if (std::size_t(last) + 1 != N) {
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (std::size_t(table[i].value) != i || table[i].name.empty()) {
      return false;
    }
  }
  return true;
}

/// Whether `table` names `value` (false for a value cast from a number out of the enum).
template <class E, std::size_t N>
constexpr bool in_table(const Named<E> (&table)[N], E value) {
  for (const Named<E>& row : table) {
    if (row.value == value) {
      return true;
    }
  }
  return false;
}

/// The name of `value` in `table`; "?" for a value that it does not name.
template <class E, std::size_t N>
constexpr std::string_view name_of(const Named<E> (&table)[N], E value) {
  for (const Named<E>& row : table) {
    if (row.value == value) {
      return row.name;
    }
  }
  return "?";
}

/// The value that `table` names `name`; nullopt for a name that is not in it.
template <class E, std::size_t N>
constexpr std::optional<E> value_named(const Named<E> (&table)[N], std::string_view name) {
  for (const Named<E>& row : table) {
    if (row.name == name) {
      return row.value;
    }
  }
  return std::nullopt;
}

/// The names of `table` in its order, joined by ", ": "apple, pear".
template <class E, std::size_t N>
std::string name_list(const Named<E> (&table)[N]) {
  std::string list;
  for (const Named<E>& row : table) {
    list += list.empty() ? "" : ", ";
    list += row.name;
  }
  return list;
}

}  // namespace flowsculpt::core
