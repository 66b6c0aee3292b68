// An array stored in fixed-size chunks that copies share until one of them
// writes: copying it copies one pointer per chunk, and a write clones only the
// chunk it lands in (when another copy still holds that chunk). Search states
// are decompositions that differ from their parent in a few vertices and the
// labels of two pants; with their mesh arrays in CowArrays, a state costs
// what its move changed, not a copy of the mesh (docs/search.md, "Memory").
//
// Reads go through the const operator[] (two loads). The non-const
// operator[] is a write: it clones a shared chunk first, so code that only
// reads should read through a const reference. Copies may be read by several
// threads at once; one copy must not be written by two threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <compare>
#include <cstddef>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

namespace tailor::core {

template <class T>
class CowArray {
 public:
  static constexpr std::size_t kChunkShift = 10;
  static constexpr std::size_t kChunkSize = std::size_t{1} << kChunkShift;  // elements
  static constexpr std::size_t kMask = kChunkSize - 1;
  using value_type = T;
  using size_type = std::size_t;

  CowArray() = default;
  CowArray(const std::vector<T>& values) { assign(values.begin(), values.end()); }  // NOLINT
  CowArray& operator=(const std::vector<T>& values) {
    assign(values.begin(), values.end());
    return *this;
  }

  size_type size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](size_type i) const {
    assert(i < size_);
    return (*chunks_[i >> kChunkShift])[i & kMask];
  }
  /// A write: clones the element's chunk if another copy shares it.
  T& operator[](size_type i) {
    assert(i < size_);
    return unique(i >> kChunkShift)[i & kMask];
  }

  void push_back(const T& value) {
    if ((size_ & kMask) == 0) {
      chunks_.push_back(std::make_shared<Chunk>());
      chunks_.back()->reserve(kChunkSize);
    }
    unique(chunks_.size() - 1).push_back(value);
    ++size_;
  }
  void resize(size_type n, const T& value = T()) {
    if (n < size_) {
      chunks_.resize((n + kMask) >> kChunkShift);
      if (n & kMask) unique(chunks_.size() - 1).resize(n & kMask);
      size_ = n;
      return;
    }
    while (size_ < n) push_back(value);
  }
  template <class It>
  void assign(It first, It last) {
    clear();
    if constexpr (std::random_access_iterator<It>) {  // chunk by chunk
      while (last - first > 0) {
        const auto n = std::min<std::ptrdiff_t>(last - first, kChunkSize);
        auto chunk = std::make_shared<Chunk>();
        chunk->reserve(kChunkSize);
        chunk->assign(first, first + n);
        chunks_.push_back(std::move(chunk));
        size_ += static_cast<size_type>(n);
        first += n;
      }
    } else {
      for (; first != last; ++first) push_back(*first);
    }
  }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }

  /// A contiguous copy (for APIs that take a std::vector).
  std::vector<T> to_vector() const {
    std::vector<T> out;
    out.reserve(size_);
    for (const auto& c : chunks_) out.insert(out.end(), c->begin(), c->end());
    return out;
  }

  /// Chunks this array holds in common with `other` (at the same index).
  size_type shared_chunks(const CowArray& other) const {
    size_type n = 0;
    for (size_type c = 0; c < chunks_.size() && c < other.chunks_.size(); ++c)
      n += chunks_[c] == other.chunks_[c];
    return n;
  }
  size_type chunks() const { return chunks_.size(); }

  bool operator==(const CowArray& other) const {
    if (size_ != other.size_) return false;
    for (size_type c = 0; c < chunks_.size(); ++c)
      if (chunks_[c] != other.chunks_[c] && *chunks_[c] != *other.chunks_[c]) return false;
    return true;
  }
  friend bool operator==(const CowArray& a, const std::vector<T>& b) {
    if (a.size() != b.size()) return false;
    for (size_type i = 0; i < b.size(); ++i)
      if (!(a[i] == b[i])) return false;
    return true;
  }

  /// Random access; stepping through a chunk is a pointer increment (full
  /// scans run at a vector's speed).
  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = T;
    using difference_type = std::ptrdiff_t;
    using pointer = const T*;
    using reference = const T&;
    const_iterator() = default;
    const_iterator(const CowArray* a, size_type i) : a_(a), i_(i) { seek(); }
    reference operator*() const { return *p_; }
    pointer operator->() const { return p_; }
    reference operator[](difference_type k) const { return (*a_)[i_ + k]; }
    const_iterator& operator++() {
      ++i_;
      if ((i_ & kMask) == 0)
        seek();
      else
        ++p_;
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator old = *this;
      ++*this;
      return old;
    }
    const_iterator& operator--() { return *this -= 1; }
    const_iterator operator--(int) {
      const_iterator old = *this;
      --*this;
      return old;
    }
    const_iterator& operator+=(difference_type k) {
      i_ = static_cast<size_type>(static_cast<difference_type>(i_) + k);
      seek();
      return *this;
    }
    const_iterator& operator-=(difference_type k) { return *this += -k; }
    friend const_iterator operator+(const_iterator it, difference_type k) { return it += k; }
    friend const_iterator operator+(difference_type k, const_iterator it) { return it += k; }
    friend const_iterator operator-(const_iterator it, difference_type k) { return it -= k; }
    friend difference_type operator-(const const_iterator& a, const const_iterator& b) {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const const_iterator& a, const const_iterator& b) {
      return a.i_ == b.i_;
    }
    friend auto operator<=>(const const_iterator& a, const const_iterator& b) {
      return a.i_ <=> b.i_;
    }

   private:
    void seek() {
      p_ = a_ && i_ < a_->size_ ? a_->chunks_[i_ >> kChunkShift]->data() + (i_ & kMask) : nullptr;
    }
    const CowArray* a_ = nullptr;
    size_type i_ = 0;
    const T* p_ = nullptr;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size_}; }

 private:
  using Chunk = std::vector<T>;
  Chunk& unique(size_type c) {
    std::shared_ptr<Chunk>& p = chunks_[c];
    if (p.use_count() == 1) {
      // Ours alone: pairs with the release of the last other copy, so that
      // copy's reads happen before this write.
      std::atomic_thread_fence(std::memory_order_acquire);
    } else {
      auto copy = std::make_shared<Chunk>();
      copy->reserve(kChunkSize);
      copy->assign(p->begin(), p->end());
      p = std::move(copy);
    }
    return *p;
  }

  std::vector<std::shared_ptr<Chunk>> chunks_;
  size_type size_ = 0;
};

}  // namespace tailor::core
