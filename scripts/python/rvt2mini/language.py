"""The policy's own text encoder's tokenizer: lower-case words of the training instructions."""

import re
from typing import Iterable, List

PAD, UNK = 0, 1


def words(text: str) -> List[str]:
    return re.findall(r"[a-z0-9]+", text.lower())


class Vocabulary:
    """Word ids: 0 padding, 1 unknown, then every word of the training instructions (sorted)."""

    def __init__(self, tokens: List[str]):
        self.tokens = list(tokens)
        self.ids = {t: i for i, t in enumerate(self.tokens)}

    @classmethod
    def build(cls, instructions: Iterable[str]) -> "Vocabulary":
        found = sorted({w for text in instructions for w in words(text)})
        return cls(["<pad>", "<unk>"] + found)

    def encode(self, text: str, length: int) -> List[int]:
        """`length` ids: the words (truncated), then padding."""
        ids = [self.ids.get(w, UNK) for w in words(text)][:length]
        return ids + [PAD] * (length - len(ids))

    def __len__(self) -> int:
        return len(self.tokens)
