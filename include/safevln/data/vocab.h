// Instruction vocabulary with the exact semantics of habitat-lab's VocabDict (the
// `instruction_vocab` object of R2R-CE files) and a VLN-CE compatible tokenizer.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

namespace safevln {

struct Vocab {
  static constexpr const char* kPadToken = "<pad>";
  static constexpr const char* kUnkToken = "<unk>";

  // word_list[i] is the word of index i (the file's `itos` is the same list, `stoi` and
  // `word2idx_dict` are its inverse); num_vocab == word_list.size().
  std::vector<std::string> word_list;
  std::unordered_map<std::string, int> word2idx;
  int num_vocab = 0;
  int unk_index = 1;  // UNK_INDEX
  int pad_index = 0;  // PAD_INDEX

  // Builds word2idx, num_vocab and the special indices from `words`; like VocabDict._build it
  // prepends <unk> when the list lacks it. A list without <pad> gets pad_index -1.
  static Vocab FromWordList(std::vector<std::string> words);

  // VocabDict.word2idx: unknown words map to unk_index.
  int WordToIndex(const std::string& word) const;
  bool operator==(const Vocab& o) const;
  bool operator!=(const Vocab& o) const { return !(*this == o); }
};

// "" when `a` and `b` are the same vocabulary; else where they first differ, e.g. "word 17 is
// \"lamp\" here but \"chair\" in the other" or "100 words here but 2504 in the other".
std::string VocabDifference(const Vocab& a, const Vocab& b);

// VLN-CE's fixed instruction length: instruction_tokens are right-padded with PAD (0) to it.
constexpr int kInstructionLength = 200;

// habitat/datasets/utils.py `tokenize` with VocabDict.tokenize_and_index's arguments
// (keep ["'s"], remove [",", "?"]): lower-case, insert a space before "'s", delete ',' and
// '?', split on runs of [^\w-]+ keeping the runs, strip whitespace, drop empty pieces.
// `\w` and lower() follow Python's Unicode semantics exactly for ASCII and Latin-1, and for the
// common punctuation, symbol and combining-mark blocks; other code points count as word
// characters and are not case-folded beyond Latin Extended-A, basic Greek and Cyrillic (the
// R2R-CE text is pure ASCII). Input is UTF-8; an invalid byte is read as its Latin-1 character.
std::vector<std::string> Tokenize(const std::string& text);

// VocabDict.tokenize_and_index (unpadded).
std::vector<int> TokenizeAndIndex(const Vocab& vocab, const std::string& text);

// Right-pads with vocab PAD (0) or truncates to `length` (VLN-CE keeps the first tokens).
std::vector<int> PadTokens(std::vector<int> ids, int length = kInstructionLength,
                           int pad_index = 0);

// The instruction_tokens array R2R-CE stores for `text`.
std::vector<int> InstructionTokens(const Vocab& vocab, const std::string& text,
                                   int length = kInstructionLength);

// Vocabulary for our own benchmark, ordered like R2R-CE's: "<pad>" (0), "<unk>" (1), then
// every token produced by Tokenize() that occurs at least `min_count` times over `texts`,
// sorted by byte order (equal to Python's code point order for UTF-8). The result depends only
// on the multiset of texts, not on their order.
Vocab BuildVocab(const std::vector<std::string>& texts, int min_count = 1);

}  // namespace safevln
