<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence>
      <Face name="face"/>
      <Sequence name="seq">
        <GoTo name="g1"/>
        <GoTo name="g2"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel><Condition ID="Face"/><Action ID="GoTo"/></TreeNodesModel>
</root>
