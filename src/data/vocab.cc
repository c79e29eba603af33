#include "safevln/data/vocab.h"

#include <algorithm>
#include <map>

#include "safevln/core/printable.h"

namespace safevln {

Vocab Vocab::FromWordList(std::vector<std::string> words) {
  if (std::find(words.begin(), words.end(), kUnkToken) == words.end()) {
    words.insert(words.begin(), kUnkToken);
  }
  Vocab v;
  v.word_list = std::move(words);
  v.num_vocab = static_cast<int>(v.word_list.size());
  v.word2idx.reserve(v.word_list.size());
  for (int i = 0; i < v.num_vocab; ++i) {
    // Python's dict comprehension keeps the last index of a duplicated word.
    v.word2idx[v.word_list[i]] = i;
  }
  v.unk_index = v.word2idx.at(kUnkToken);
  const auto pad = v.word2idx.find(kPadToken);
  v.pad_index = pad == v.word2idx.end() ? -1 : pad->second;
  return v;
}

int Vocab::WordToIndex(const std::string& word) const {
  const auto it = word2idx.find(word);
  return it == word2idx.end() ? unk_index : it->second;
}

bool Vocab::operator==(const Vocab& o) const {
  return word_list == o.word_list && word2idx == o.word2idx && num_vocab == o.num_vocab &&
         unk_index == o.unk_index && pad_index == o.pad_index;
}

std::string VocabDifference(const Vocab& a, const Vocab& b) {
  const size_t n = std::min(a.word_list.size(), b.word_list.size());
  for (size_t i = 0; i < n; ++i) {
    if (a.word_list[i] != b.word_list[i]) {
      return "word " + std::to_string(i) + " is \"" + PrintableExcerpt(a.word_list[i]) +
             "\" here but \"" + PrintableExcerpt(b.word_list[i]) + "\" in the other";
    }
  }
  if (a.word_list.size() != b.word_list.size()) {
    return std::to_string(a.word_list.size()) + " words here but " +
           std::to_string(b.word_list.size()) + " in the other";
  }
  if (a.unk_index != b.unk_index || a.pad_index != b.pad_index) {
    return "the same words, but other <unk>/<pad> indices";
  }
  return "";
}

std::vector<int> TokenizeAndIndex(const Vocab& vocab, const std::string& text) {
  std::vector<int> ids;
  for (const auto& w : Tokenize(text)) ids.push_back(vocab.WordToIndex(w));
  return ids;
}

std::vector<int> PadTokens(std::vector<int> ids, int length, int pad_index) {
  ids.resize(static_cast<size_t>(std::max(length, 0)), pad_index);
  return ids;
}

std::vector<int> InstructionTokens(const Vocab& vocab, const std::string& text, int length) {
  // The files pad with 0 (PAD_INDEX); a vocab without <pad> still pads with 0 like VLN-CE.
  return PadTokens(TokenizeAndIndex(vocab, text), length,
                   vocab.pad_index >= 0 ? vocab.pad_index : 0);
}

Vocab BuildVocab(const std::vector<std::string>& texts, int min_count) {
  std::map<std::string, int> counts;  // ordered by bytes == Python's sorted() on code points
  for (const auto& t : texts) {
    for (auto& w : Tokenize(t)) ++counts[std::move(w)];
  }
  std::vector<std::string> words = {Vocab::kPadToken, Vocab::kUnkToken};
  for (const auto& [w, n] : counts) {
    if (n >= min_count && w != Vocab::kPadToken && w != Vocab::kUnkToken) words.push_back(w);
  }
  return Vocab::FromWordList(std::move(words));
}

}  // namespace safevln
