<root BTCPP_format="4" main_tree_to_execute="Patrol">
  <BehaviorTree ID="Patrol">
    <ReactiveSequence name="Guarded">
      <IsPathClear name="PathClear"/>
      <MoveTo name="Move"/>
    </ReactiveSequence>
  </BehaviorTree>
</root>
